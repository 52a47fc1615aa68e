/* ft4cal cohesion model HVDW (history-dependent van der Waals) for
   LIGGGHTS 3.8 (docs/contact-law.md#cohesion-models).

   Attractive normal force while the surfaces overlap:
       F = A_H / (6 D²) · R*,  with A_H chosen per contact so that F(D_max) = Bo·W,
       hence  F = Bo · W · (D_max / D)²
       D = (D_max - D_min) · exp(-k · F_h,max) + D_min
   F_h,max  largest elastic Hertz force k_n·δn [N] since the contact began,
            this step included (per-contact history `ft4_hvdw_Fhmax`),
   Bo `initialBondNumber` [-] (Bo at D_max), k `distanceCoefficient` [1/N],
   D_max `maximumDistance` [m] (scalar, default 10e-9),
   D_min `minimumDistance` [m] (scalar, default 4e-9),
   g `bondGravity` [m/s²] (scalar, default 9.81). */
#ifdef COHESION_MODEL
COHESION_MODEL(COHESION_HVDW,hvdw,42)
#else
#ifndef COHESION_MODEL_HVDW_H_
#define COHESION_MODEL_HVDW_H_

#include "contact_models.h"
#include "cohesion_model_base.h"
#include "ft4_cohesion_common.h"

namespace LIGGGHTS {
namespace ContactModels {

  template<>
  class CohesionModel<COHESION_HVDW> : public CohesionModelBase {
  public:
    CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c) :
        CohesionModelBase(lmp, hsetup, c), bondNumber(NULL), distanceCoeff(NULL),
        maxDistance(FT4::DEFAULT_MAXIMUM_DISTANCE), minDistance(FT4::DEFAULT_MINIMUM_DISTANCE),
        gravity(FT4::DEFAULT_BOND_GRAVITY), tangentialReduce_(false) {}

    void registerSettings(Settings &settings)
    {
        settings.registerOnOff("tangential_reduce", tangentialReduce_, false);
    }

    inline void postSettings(IContactHistorySetup *hsetup, ContactModelBase *)
    {
        maxHertz.setup(hsetup, "ft4_hvdw_Fhmax");
    }

    void connectToProperties(PropertyRegistry &registry)
    {
        registry.registerProperty("initialBondNumber", &FT4::createInitialBondNumber);
        registry.registerProperty("distanceCoefficient", &FT4::createDistanceCoefficient);
        registry.registerProperty("maximumDistance", &FT4::createMaximumDistance);
        registry.registerProperty("minimumDistance", &FT4::createMinimumDistance);
        registry.registerProperty("bondGravity", &FT4::createBondGravity);
        registry.connect("initialBondNumber", bondNumber, "cohesion_model hvdw");
        registry.connect("distanceCoefficient", distanceCoeff, "cohesion_model hvdw");
        registry.connect("maximumDistance", maxDistance, "cohesion_model hvdw");
        registry.connect("minimumDistance", minDistance, "cohesion_model hvdw");
        registry.connect("bondGravity", gravity, "cohesion_model hvdw");
        if (minDistance > maxDistance)
            error->all(FLERR, "cohesion model hvdw: minimumDistance must not exceed maximumDistance");
        if (force->cg_active())
            error->cg(FLERR, "cohesion model hvdw");
    }

    void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces)
    {
        const int it = sidata.itype, jt = sidata.jtype;
        const double Fhmax = maxHertz.update(update, sidata, FT4::elasticNormalForce(sidata));
        const double D = (maxDistance - minDistance) * FT4::expUnderflowing(-distanceCoeff[it][jt] * Fhmax) + minDistance;
        const double ratio = maxDistance / D;
        const double W = FT4::referenceWeight(atom, sidata, gravity);
        const double F = bondNumber[it][jt] * W * ratio * ratio;
        FT4::applyAttraction(sidata, i_forces, j_forces, F, tangentialReduce_);
    }

    inline void endSurfacesIntersect(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
    void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}

    void surfacesClose(SurfacesCloseData &scdata, ForceData &, ForceData &)
    {
        if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
        maxHertz.reset(scdata);
    }

  private:
    double **bondNumber;
    double **distanceCoeff;
    double maxDistance;
    double minDistance;
    double gravity;
    bool tangentialReduce_;
    FT4::RunningMaximum maxHertz;
  };

}
}
#endif
#endif
