/* ft4cal: registers cohesion model 'hsf' and its hertz/history variants
   (rolling off and cdt; pair and wall) when the plugin is loaded. */
#include "ft4_register.h"

namespace {
struct RegisterFt4HSF {
    RegisterFt4HSF()
    {
        LIGGGHTS::ContactModels::Factory::instance().addCohesionModel("hsf", LIGGGHTS::ContactModels::COHESION_HSF);
        FT4Plugin::registerDeckVariants<LIGGGHTS::ContactModels::COHESION_HSF>();
    }
} registerFt4HSF;
}
