/* ft4cal: registers cohesion model 'hvdw' and its hertz/history variants
   (rolling off and cdt; pair and wall) when the plugin is loaded. */
#include "ft4_register.h"

namespace {
struct RegisterFt4HVDW {
    RegisterFt4HVDW()
    {
        LIGGGHTS::ContactModels::Factory::instance().addCohesionModel("hvdw", LIGGGHTS::ContactModels::COHESION_HVDW);
        FT4Plugin::registerDeckVariants<LIGGGHTS::ContactModels::COHESION_HVDW>();
    }
} registerFt4HVDW;
}
