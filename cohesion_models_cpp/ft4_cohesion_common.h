/* ft4cal cohesion models for LIGGGHTS 3.8 — shared helpers.

   Formulas and property names: docs/contact-law.md#cohesion-models. Everything here is used by the
   four model headers (cohesion_model_sjkr3.h, _sjkr_hys.h, _hvdw.h, _hsf.h).
   Only include this file from those headers; it has no COHESION_MODEL line. */
#ifndef FT4_COHESION_COMMON_H_
#define FT4_COHESION_COMMON_H_

#include "pointers.h"
#include "atom.h"
#include "update.h"
#include "modify.h"
#include "error.h"
#include "global_properties.h"
#include "property_registry.h"
#include "contact_interface.h"
#include "contact_model_constants.h"
#include <cmath>
#include <string>

namespace LIGGGHTS {
namespace ContactModels {
namespace FT4 {

/// Standard gravity [m/s²] used in the reference weight unless the scalar
/// property `bondGravity` is given.
static const double DEFAULT_BOND_GRAVITY = 9.81;
/// HVDW default maximum separation distance D_max [m] (docs/contact-law.md#cohesion-models decision).
static const double DEFAULT_MAXIMUM_DISTANCE = 10e-9;
/// HVDW minimum separation distance D_min [m] (docs/contact-law.md#cohesion-models).
static const double DEFAULT_MINIMUM_DISTANCE = 4e-9;

/// exp(x), answering 0 directly far below the underflow threshold. For
/// x < -746, e^x < 2^-1076, less than half the smallest subnormal, so exp
/// rounds it to +0 exactly: the same value, without glibc's underflow path
/// (errno ERANGE), which took 12 % of the HSF kernel deck's time
/// (perf on the kernel deck: xflow 11.8 %, with_errno 0.7 %). Contacts
/// reach it all the time: F_h,max/W is ~10^3 or more at FT4 stresses.
inline double expUnderflowing(double x)
{
    return x < -746.0 ? 0.0 : exp(x);
}

/// Reference weight of a contact [N]:  W = ρ g π d³ / 6
/// with d = 2·(2 r_i r_j/(r_i + r_j)) for a pair, d = 2 r_i on a wall, and
/// ρ the mean of the two particle densities (a wall contact: the particle's).
inline double referenceWeight(const LAMMPS_NS::Atom *atom, const SurfacesIntersectData &sidata, double gravity)
{
    const double ri = sidata.radi;
    double d, rho;
    if (sidata.is_wall) {
        d = 2.0 * ri;
        rho = atom->density[sidata.i];
    } else {
        const double rj = sidata.radj;
        d = 4.0 * ri * rj / (ri + rj);
        rho = 0.5 * (atom->density[sidata.i] + atom->density[sidata.j]);
    }
    return rho * gravity * M_PI * d * d * d / 6.0;
}

/// Contact area as in LIGGGHTS sjkr2 [m²]: A = 2π (2R*) δn for a pair,
/// A = 2π r_i δn on a wall (δn the overlap).
inline double contactArea(const SurfacesIntersectData &sidata)
{
    const double ri = sidata.radi;
    if (sidata.is_wall)
        return 2.0 * M_PI * ri * sidata.deltan;
    const double rj = sidata.radj;
    return 2.0 * M_PI * (2.0 * ri * rj / (ri + rj)) * sidata.deltan;
}

/// Elastic Hertz normal force of this step [N]: F_h = k_n δn (no damping);
/// k_n was set by the normal model, which runs before the cohesion model.
inline double elasticNormalForce(const SurfacesIntersectData &sidata)
{
    return sidata.kn * sidata.deltan;
}

/// Adds the attractive normal force of magnitude `attraction` [N] to the
/// contact (along -en on i, +en on j), optionally lowering sidata.Fn (which
/// enters the Coulomb limit of the tangential model) like sjkr2's
/// `tangential_reduce`. Wall forces are scaled once by sidata.area_ratio
/// (1 except for multi-element mesh contacts).
inline void applyAttraction(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces,
                            double attraction, bool tangentialReduce)
{
    double Fn_coh = -attraction;
    if (sidata.is_wall)
        Fn_coh *= sidata.area_ratio;
    if (tangentialReduce)
        sidata.Fn += Fn_coh;
    if (sidata.contact_flags)
        *sidata.contact_flags |= CONTACT_COHESION_MODEL;
    const double fx = Fn_coh * sidata.en[0];
    const double fy = Fn_coh * sidata.en[1];
    const double fz = Fn_coh * sidata.en[2];
    i_forces.delta_F[0] += fx;
    i_forces.delta_F[1] += fy;
    i_forces.delta_F[2] += fz;
    if (!sidata.is_wall) {
        j_forces.delta_F[0] -= fx;
        j_forces.delta_F[1] -= fy;
        j_forces.delta_F[2] -= fz;
    }
}

/// A per-contact running maximum kept in two contact-history slots:
/// [0] the maximum, [1] the time step of its last update.
///
/// The maximum includes the current step. It is written only on real force
/// passes (computeflag && shearupdate; the set-up pass of a run only reads).
/// It restarts from zero when the contact was not in touch on the previous
/// step: LIGGGHTS keeps a neighbour's history until the next re-neighbouring
/// even after the contact has opened (surfacesClose is not called with the
/// default contact distance factor 1), so the step stamp is what detects an
/// opening reliably, for pairs, ghosts, walls and after restarts alike.
/// Both slots are symmetric (newton flag "0"): j sees the same values as i.
class RunningMaximum {
public:
    RunningMaximum() : offset_(-1) {}

    void setup(IContactHistorySetup *hsetup, const std::string &name)
    {
        offset_ = hsetup->add_history_value(name, "0");
        hsetup->add_history_value(name + "_step", "0");
    }

    /// max(previous maximum of this contact, value); stores it on real passes.
    inline double update(const LAMMPS_NS::Update *upd, SurfacesIntersectData &sidata, double value) const
    {
        if (!sidata.contact_history)
            return value;
        double *h = &sidata.contact_history[offset_];
        const double now = static_cast<double>(upd->ntimestep);
        const bool continuous = (h[1] == now - 1.0) || (h[1] == now);
        const double previous = continuous ? h[0] : 0.0;
        const double maximum = value > previous ? value : previous;
        if (sidata.computeflag && sidata.shearupdate) {
            h[0] = maximum;
            h[1] = now;
        }
        return maximum;
    }

    /// Contact opened (or never touched): forget the maximum.
    inline void reset(SurfacesCloseData &scdata) const
    {
        if (!scdata.contact_history)
            return;
        scdata.contact_history[offset_] = 0.0;
        scdata.contact_history[offset_ + 1] = -1.0;
    }

private:
    int offset_;
};

/// Creator of a per-type-pair property read from `fix property/global NAME
/// peratomtypepair n ...`, values checked to lie in [lo, hi].
#define FT4_PAIR_PROPERTY_CREATOR(FUNC, NAME, LO, HI)                                        \
    inline MatrixProperty *FUNC(PropertyRegistry &registry, const char *caller, bool sanity) \
    {                                                                                        \
        return MODEL_PARAMS::createPerTypePairProperty(registry, NAME, caller, sanity, LO, HI); \
    }

/// Creator of an optional scalar property `fix property/global NAME scalar v`
/// that falls back to DEFAULT when the deck does not define it.
#define FT4_OPTIONAL_SCALAR_CREATOR(FUNC, NAME, DEFAULT, LO, HI)                                   \
    inline ScalarProperty *FUNC(PropertyRegistry &registry, const char *caller, bool sanity)       \
    {                                                                                              \
        LAMMPS_NS::LAMMPS *lmp = registry.getLAMMPS();                                             \
        if (lmp->modify->find_fix_property(NAME, "property/global", "scalar", 0, 0, caller, false)) \
            return MODEL_PARAMS::createScalarProperty(registry, NAME, caller, sanity, LO, HI);     \
        ScalarProperty *scalar = new ScalarProperty();                                             \
        scalar->data = DEFAULT;                                                                    \
        return scalar;                                                                             \
    }

FT4_PAIR_PROPERTY_CREATOR(createCohesionEnergyDensityFt4, "cohesionEnergyDensity", 0.0, 1e20)
FT4_PAIR_PROPERTY_CREATOR(createInitialBondNumber, "initialBondNumber", 0.0, 1e20)
FT4_PAIR_PROPERTY_CREATOR(createMaximumBondNumber, "maximumBondNumber", 0.0, 1e20)
FT4_PAIR_PROPERTY_CREATOR(createHysteresisFactor, "hysteresisFactor", 0.0, 1.0)
FT4_PAIR_PROPERTY_CREATOR(createDistanceCoefficient, "distanceCoefficient", 0.0, 1e20)
FT4_OPTIONAL_SCALAR_CREATOR(createBondGravity, "bondGravity", DEFAULT_BOND_GRAVITY, 0.0, 1e20)
FT4_OPTIONAL_SCALAR_CREATOR(createMaximumDistance, "maximumDistance", DEFAULT_MAXIMUM_DISTANCE, 1e-30, 1e20)
FT4_OPTIONAL_SCALAR_CREATOR(createMinimumDistance, "minimumDistance", DEFAULT_MINIMUM_DISTANCE, 1e-30, 1e20)

} // namespace FT4
} // namespace ContactModels
} // namespace LIGGGHTS

#endif
