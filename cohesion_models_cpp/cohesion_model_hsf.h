/* ft4cal cohesion model HSF (history-dependent saturating force) for
   LIGGGHTS 3.8 (docs/contact-law.md#cohesion-models).

   Attractive normal force while the surfaces overlap:
       F = (F_max - F_i) · (1 - exp(-F_h,max / F_g)) + F_i
       F_max = Bo_max · W,  F_i = Bo_i · W,  F_g = W
   F_h,max  largest elastic Hertz force k_n·δn [N] since the contact began,
            this step included (per-contact history `ft4_hsf_Fhmax`),
   Bo_i `initialBondNumber` [-], Bo_max `maximumBondNumber` [-],
   W reference weight ρ g π d³/6 [N], g `bondGravity` (default 9.81). */
#ifdef COHESION_MODEL
COHESION_MODEL(COHESION_HSF,hsf,43)
#else
#ifndef COHESION_MODEL_HSF_H_
#define COHESION_MODEL_HSF_H_

#include "contact_models.h"
#include "cohesion_model_base.h"
#include "ft4_cohesion_common.h"

namespace LIGGGHTS {
namespace ContactModels {

  template<>
  class CohesionModel<COHESION_HSF> : public CohesionModelBase {
  public:
    CohesionModel(LAMMPS *lmp, IContactHistorySetup *hsetup, class ContactModelBase *c) :
        CohesionModelBase(lmp, hsetup, c), initialBond(NULL), maximumBond(NULL),
        gravity(FT4::DEFAULT_BOND_GRAVITY), tangentialReduce_(false) {}

    void registerSettings(Settings &settings)
    {
        settings.registerOnOff("tangential_reduce", tangentialReduce_, false);
    }

    inline void postSettings(IContactHistorySetup *hsetup, ContactModelBase *)
    {
        maxHertz.setup(hsetup, "ft4_hsf_Fhmax");
    }

    void connectToProperties(PropertyRegistry &registry)
    {
        registry.registerProperty("initialBondNumber", &FT4::createInitialBondNumber);
        registry.registerProperty("maximumBondNumber", &FT4::createMaximumBondNumber);
        registry.registerProperty("bondGravity", &FT4::createBondGravity);
        registry.connect("initialBondNumber", initialBond, "cohesion_model hsf");
        registry.connect("maximumBondNumber", maximumBond, "cohesion_model hsf");
        registry.connect("bondGravity", gravity, "cohesion_model hsf");
        if (force->cg_active())
            error->cg(FLERR, "cohesion model hsf");
    }

    void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces)
    {
        const int it = sidata.itype, jt = sidata.jtype;
        const double Fhmax = maxHertz.update(update, sidata, FT4::elasticNormalForce(sidata));
        const double W = FT4::referenceWeight(atom, sidata, gravity);
        const double Fi = initialBond[it][jt] * W;
        const double Fmax = maximumBond[it][jt] * W;
        const double F = (Fmax - Fi) * (1.0 - FT4::expUnderflowing(-Fhmax / W)) + Fi;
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
    double **initialBond;
    double **maximumBond;
    double gravity;
    bool tangentialReduce_;
    FT4::RunningMaximum maxHertz;
  };

}
}
#endif
#endif
