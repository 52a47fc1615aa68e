/* ft4cal: registers cohesion model 'hvdw' and its hertz/history variants
   (rolling off and cdt; pair and wall) when the plugin is loaded. */
#include "ft4_register.h"
#include "ft4_fused_pair.h"

namespace {
struct RegisterFt4HVDW {
    RegisterFt4HVDW()
    {
        LIGGGHTS::ContactModels::Factory::instance().addCohesionModel("hvdw", LIGGGHTS::ContactModels::COHESION_HVDW);
        FT4Plugin::registerFusedDeckVariants<LIGGGHTS::ContactModels::COHESION_HVDW>();
    }
} registerFt4HVDW;
}
