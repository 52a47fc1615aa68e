/* ft4cal: registers cohesion model 'hsf' and its hertz/history variants
   (rolling off and cdt; pair and wall) when the plugin is loaded. */
#include "ft4_register.h"
#include "ft4_fused_pair.h"

namespace {
struct RegisterFt4HSF {
    RegisterFt4HSF()
    {
        LIGGGHTS::ContactModels::Factory::instance().addCohesionModel("hsf", LIGGGHTS::ContactModels::COHESION_HSF);
        FT4Plugin::registerFusedDeckVariants<LIGGGHTS::ContactModels::COHESION_HSF>();
    }
} registerFt4HSF;
}
