/* ft4cal: registers cohesion model 'sjkr_hys' and its hertz/history variants
   (rolling off and cdt; pair and wall) when the plugin is loaded. */
#include "ft4_register.h"

namespace {
struct RegisterFt4SJKR_HYS {
    RegisterFt4SJKR_HYS()
    {
        LIGGGHTS::ContactModels::Factory::instance().addCohesionModel("sjkr_hys", LIGGGHTS::ContactModels::COHESION_SJKR_HYS);
        FT4Plugin::registerDeckVariants<LIGGGHTS::ContactModels::COHESION_SJKR_HYS>();
    }
} registerFt4SJKR_HYS;
}
