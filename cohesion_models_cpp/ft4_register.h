/* ft4cal: registration of optimised granular style variants in Debian's
   LIGGGHTS 3.8 from a plugin (no LIGGGHTS rebuild).

   LIGGGHTS picks a compiled pair/wall implementation by the 30-bit hash of
   (normal, tangential, cohesion, rolling, surface) model ids; a hash that has
   no compiled variant runs the generic one, which only knows the built-in
   models. Each ft4_register_*.cpp registers, at load time, the variants that
   the ft4cal decks use and Debian's library does not compile.

   Include order matters: fix_insert_stream.h must come before
   pair_gran_base.h (the shipped fix_insert_stream_predefined.h is incomplete),
   and the generated style_*_model.h headers (build dir) must list the ft4cal
   models. Do not include granular_styles.h: it defines the library's own
   registration class. */
#ifndef FT4_REGISTER_H_
#define FT4_REGISTER_H_

#include <mpi.h>
#include "fix_insert_stream.h"
#include "contact_models.h"
#include "granular_pair_style.h"
#include "granular_wall.h"
#include "pair_gran_base.h"
#include "fix_wall_gran_base.h"
#include "ft4_build.h" // FT4_OPTIMISED_KERNELS, written by liggghts/build-plugins.sh

namespace FT4Plugin {

using namespace LIGGGHTS;
using namespace LIGGGHTS::ContactModels;

template<typename T>
LIGGGHTS::PairStyles::IGranularPairStyle *createPair(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *parent, const int64_t hash)
{
    return new T(lmp, parent, hash);
}

template<typename T>
LIGGGHTS::Walls::IGranularWall *createWall(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::FixWallGran *parent, const int64_t hash)
{
    return new T(lmp, parent, hash);
}

/// LIGGGHTS's composite contact model with the sub-model calls of one
/// contact (surface, normal, cohesion, tangential, rolling) inlined into one
/// out-of-line body: GCC otherwise calls the surface, normal and tangential
/// models out of line, and the flattened body runs the kernel deck
/// (liggghts/verify/kernel.in) 1.12x as fast. The operations and their order
/// are unchanged, so are the forces, bit for bit:
/// `FT4_KERNELS=reference liggghts/build-plugins.sh` builds the plain
/// composition (and no fused pair kernel, ft4_fused_pair.h) as the
/// reference; tests/integration/plugins.rs compares the two builds' final
/// states exactly. Walls keep this flattened model. Inlining the body into the pair
/// loop as well was slower (0.94x).
template<typename Style>
class FlatContactModel : public ContactModel<Style>
{
public:
    FlatContactModel(LAMMPS_NS::LAMMPS *lmp, IContactHistorySetup *hsetup, bool is_wall, const int64_t hash)
        : ContactModel<Style>(lmp, hsetup, is_wall, hash)
    { }

#if FT4_OPTIMISED_KERNELS
    __attribute__((noinline, flatten)) void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces)
    {
        ContactModel<Style>::surfacesIntersect(sidata, i_forces, j_forces);
    }
#endif
};

/// Registers the wall variant of one model combination.
template<int NORMAL, int TANGENTIAL, int COHESION, int ROLLING, int SURFACE>
void registerWallVariant()
{
    typedef GranStyle<NORMAL, TANGENTIAL, COHESION, ROLLING, SURFACE> Style;
    Walls::Factory::instance().addStyle("gran", static_cast<int>(Style::HASHCODE), &createWall<Walls::Granular<FlatContactModel<Style> > >);
}

/// Registers the pair and the wall variant of one model combination.
template<int NORMAL, int TANGENTIAL, int COHESION, int ROLLING, int SURFACE>
void registerVariant()
{
    typedef GranStyle<NORMAL, TANGENTIAL, COHESION, ROLLING, SURFACE> Style;
    PairStyles::Factory::instance().addStyle("gran", static_cast<int>(Style::HASHCODE), &createPair<PairStyles::Granular<FlatContactModel<Style> > >);
    registerWallVariant<NORMAL, TANGENTIAL, COHESION, ROLLING, SURFACE>();
}

/// The ft4cal deck family: hertz / tangential history / COHESION /
/// rolling off or cdt / default surface.
template<int COHESION>
void registerDeckVariants()
{
    registerVariant<HERTZ, TANGENTIAL_HISTORY, COHESION, ROLLING_OFF, SURFACE_DEFAULT>();
    registerVariant<HERTZ, TANGENTIAL_HISTORY, COHESION, ROLLING_CDT, SURFACE_DEFAULT>();
}

} // namespace FT4Plugin

#endif
