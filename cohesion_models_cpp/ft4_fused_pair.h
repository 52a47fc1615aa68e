/* ft4cal: a fused pair kernel for the deck family hertz / tangential history
   / COHESION / rolling off or cdt / default surface.

   LIGGGHTS evaluates a pair contact through a chain of model objects that
   pass every intermediate through a shared SurfacesIntersectData; per
   contact it needs five square roots and up to six divisions in one chain
   of dependent operations, which a loop body that large does not overlap
   with the next contact's. This kernel evaluates the same formulas with the
   same operations in the same order (so the same forces, bit for bit), but
   in three passes over each particle's neighbours:
     1. gather the touching neighbours (rsq < (r_i + r_j)²);
     2. for each, independent of the others (a contact's history is its
        own): r = √rsq, 1/r, e_n, δn, R*, m*, √(R* δn), k_n, k_t, γ_n, γ_t,
        the relative velocity at the contact, the Hertz normal force and
        the cohesion (the deck's own cohesion-model class, run on the
        contact's data), so the processor overlaps one contact's square
        roots, divisions and exp with the next one's;
     3. tangential (history) and rolling forces, and the sums onto f and
        torque, in neighbour order.
   Built -O3 -fno-math-errno (Makefile): 1.47x stock sjkr2 on the kernel
   deck, every plugin model at least 1.18x (validation/plugin-kernels).
   Everything the fast path does not support (energy or virial tallies,
   contact-force storage, rigid bodies, multicontact, predefined insertion,
   an enlarged contact distance, any model setting
   other than tangential_damping, limitForce and tangential_reduce, extra
   history values) runs LIGGGHTS's own loop through `inner`, which also owns
   the settings, the properties and the restart format. */
#ifndef FT4_FUSED_PAIR_H_
#define FT4_FUSED_PAIR_H_

#include <cmath>
#include <cstring>
#include <string>
#include <vector>
#include "ft4_register.h"
#include "atom.h"
#include "force.h"
#include "modify.h"
#include "update.h"
#include "neighbor.h"
#include "neigh_list.h"
#include "comm.h"

namespace FT4Plugin {

/// Per-pair constants of the hertz / history models, read from the same
/// registry properties the LIGGGHTS models connect to.
struct HertzParams {
    double **Yeff, **Geff, **betaeff, **coeffFrict;
    HertzParams() : Yeff(NULL), Geff(NULL), betaeff(NULL), coeffFrict(NULL) {}
};

/// One touching pair: geometry, stiffness, relative velocity and the forces
/// so far (pass 2), for pass 3.
struct PairGeometry {
    int jj, j;
    double del[3], rsq, radj;
    double r, rinv, en[3], deltan, reff, kn, kt, gammat;
    double vtr[3], cri, crj, Fn, dFi[3], dFj[3];
};

/// History slots handed out from a fixed first offset: the cohesion model's
/// own copy asks for its slots as in LIGGGHTS (after the tangential model's
/// three, the only ones before them under the supported settings) without
/// adding them to the pair style a second time. The fast path checks that
/// the pair style's history has exactly that layout.
class SequentialHistory : public IContactHistorySetup {
public:
    explicit SequentialHistory(int first) : next(first) {}
    virtual int add_history_value(std::string, std::string) { return next++; }
    int next;
};

/// The tangential model's shear history: the first three slots.
static const int SHEAR_HISTORY_VALUES = 3;

template<int COHESION, int ROLLING>
class FusedPair : public PairStyles::IGranularPairStyle, protected LAMMPS_NS::Pointers {
    typedef GranStyle<HERTZ, TANGENTIAL_HISTORY, COHESION, ROLLING, SURFACE_DEFAULT> Style;
    typedef PairStyles::Granular<FlatContactModel<Style> > Inner;

    Inner inner;
    HertzParams hp;
    /// A second instance of the deck's cohesion model, run on each contact's
    /// data as LIGGGHTS runs it (same code, so the same attraction).
    CohesionModel<COHESION> cohesion;
    int historyValues;
    double **coeffRollFrict;
    bool tangentialDamping, limitForce;
    bool settingsSupported;
    bool reported, reportedFast;
    std::vector<PairGeometry> touching;
    SurfacesIntersectData sd;

public:
    FusedPair(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *parent, const int64_t hash)
        : Pointers(lmp), inner(lmp, parent, hash), cohesion(lmp, NULL, NULL), historyValues(SHEAR_HISTORY_VALUES),
          coeffRollFrict(NULL), tangentialDamping(true), limitForce(false), settingsSupported(true),
          reported(false), reportedFast(false)
    {
        std::memset(static_cast<void *>(&sd), 0, sizeof(sd)); // as LIGGGHTS clears its own
        sd.area_ratio = 1.0;
        sd.is_wall = false;
    }

    virtual void settings(int nargs, char **args, IContactHistorySetup *hsetup)
    {
        inner.settings(nargs, args, hsetup);
        // The settings the fast path follows; any other one switched on
        // leaves the contacts to LIGGGHTS's loop.
        std::vector<char *> cohesionArgs;
        for (int k = 0; k + 1 < nargs; k += 2) {
            const std::string key(args[k]), value(args[k + 1]);
            const bool on = value == "on" || value == "yes";
            if (key == "tangential_damping") tangentialDamping = on;
            else if (key == "limitForce") limitForce = on;
            else if (key == "tangential_reduce") { cohesionArgs.push_back(args[k]); cohesionArgs.push_back(args[k + 1]); }
            else if (value != "off" && value != "no") settingsSupported = false;
        }
        if (nargs % 2) settingsSupported = false;
        Settings cohesionSettings(lmp);
        cohesion.registerSettings(cohesionSettings);
        if (!cohesionArgs.empty() && !cohesionSettings.parseArguments(static_cast<int>(cohesionArgs.size()), &cohesionArgs[0]))
            settingsSupported = false;
        SequentialHistory slots(SHEAR_HISTORY_VALUES);
        cohesion.postSettings(&slots, NULL);
        historyValues = slots.next;
    }

    virtual void init_granular()
    {
        inner.init_granular();
        PropertyRegistry &registry = force->registry;
        registry.connect("Yeff", hp.Yeff, "ft4 fused pair");
        registry.connect("Geff", hp.Geff, "ft4 fused pair");
        registry.connect("betaeff", hp.betaeff, "ft4 fused pair");
        registry.connect("coeffFrict", hp.coeffFrict, "ft4 fused pair");
        if (ROLLING == ROLLING_CDT)
            registry.connect("coeffRollFrict", coeffRollFrict, "ft4 fused pair");
        cohesion.connectToProperties(registry);
    }

    virtual void write_restart_settings(FILE *fp) { inner.write_restart_settings(fp); }
    virtual void read_restart_settings(FILE *fp, int64_t hashcode) { inner.read_restart_settings(fp, hashcode); }
    virtual int get_history_offset(const std::string hname) { return inner.get_history_offset(hname); }
    virtual double stressStrainExponent() { return inner.stressStrainExponent(); }
    virtual int64_t hashcode() { return inner.hashcode(); }
    virtual bool contact_match(const std::string mtype, const std::string model) { return inner.contact_match(mtype, model); }

    virtual void compute_force(LAMMPS_NS::PairGran *pg, int eflag, int vflag, int addflag)
    {
        const char *fallback = whyNotFast(pg, eflag, vflag, addflag);
        report(fallback);
        if (fallback) {
            inner.compute_force(pg, eflag, vflag, addflag);
            return;
        }
        pg->evflag = pg->vflag_fdotr = 0;
        fastLoop(pg);
    }

private:
    /// Reasons that recur on single passes of a run that otherwise takes
    /// the fast path (thermo steps, each run's set-up): not reported.
    static const char *tallyPass() { return "energy or virial tally"; }
    static const char *setupPass() { return "a set-up pass"; }

    /// Why this pass cannot take the fast path (NULL: it can).
    const char *whyNotFast(LAMMPS_NS::PairGran *pg, int eflag, int vflag, int addflag)
    {
        if (!settingsSupported) return "a model setting it does not follow";
        if (eflag || vflag) return tallyPass();
        if (!pg->computeflag() || !pg->shearupdate()) return setupPass();
        if (!pg->listgranhistory || pg->dnum() != historyValues) return "other contact-history values";
        if (pg->storeContactForces() || pg->storeContactForcesStress() || pg->storeSumDelta() || pg->store_sum_normal_force())
            return "stored contact forces";
        if (pg->fr_pair()) return "rigid bodies";
        if (pg->cpl() && addflag) return "compute pair/gran/local";
        if (neighbor->contactDistanceFactor != 1.0) return "an enlarged contact distance";
        if (modify->n_fixes_style("insert/stream/predefined") > 0) return "fix insert/stream/predefined";
        if (atom->shapetype_flag || !atom->sphere_flag || !atom->rmass) return "non-spherical particles or per-type masses";
        return NULL;
    }

    /// Says once per run (and whenever it changes) which loop the pair
    /// contacts take, on the screen and in the log; set-up passes and
    /// thermo steps with a virial tally fall back without a word.
    void report(const char *fallback)
    {
        const bool fast = fallback == NULL;
        if (fallback == setupPass() || fallback == tallyPass())
            return;
        if (reported && fast == reportedFast) return;
        reported = true;
        reportedFast = fast;
        if (comm->me != 0) return;
        for (FILE *out : {screen, logfile}) {
            if (!out) continue;
            if (fast) fprintf(out, "ft4cal: pair contacts on the fused kernel\n");
            else fprintf(out, "ft4cal: pair contacts on LIGGGHTS's loop (fused kernel not used: %s)\n", fallback);
        }
    }

    __attribute__((flatten)) void fastLoop(LAMMPS_NS::PairGran *pg)
    {
        double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
        const double *radius = atom->radius, *rmass = atom->rmass;
        const int *type = atom->type, *mask = atom->mask;
        const int nlocal = atom->nlocal;
        const int newton_pair = force->newton_pair;
        const int inum = pg->list->inum;
        const int *ilist = pg->list->ilist, *numneigh = pg->list->numneigh;
        int **firstneigh = pg->list->firstneigh;
        int **first_contact_flag = pg->listgranhistory->firstneigh;
        double **first_contact_hist = pg->listgranhistory->firstdouble;
        const int dnum = pg->dnum();
        const int freeze_group_bit = pg->freeze_group_bit();
        const double nktv2p = force->nktv2p;
        const double dt = update->dt;
        const double sqrtFiveOverSix = 0.91287092917527685576161630466800355658790782499663875;
        sd.computeflag = pg->computeflag();
        sd.shearupdate = pg->shearupdate();

        for (int ii = 0; ii < inum; ii++) {
            const int i = ilist[ii];
            const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
            const double radi = radius[i];
            const int itype = type[i];
            int *const contact_flags = first_contact_flag[i];
            double *const all_contact_hist = first_contact_hist[i];
            const int *const jlist = firstneigh[i];
            const int jnum = numneigh[i];

            // 1. touching neighbours
            touching.clear();
            for (int jj = 0; jj < jnum; jj++) {
                const int j = jlist[jj] & NEIGHMASK;
                PairGeometry g;
                g.del[0] = xtmp - x[j][0];
                g.del[1] = ytmp - x[j][1];
                g.del[2] = ztmp - x[j][2];
                g.rsq = g.del[0] * g.del[0] + g.del[1] * g.del[1] + g.del[2] * g.del[2];
                g.radj = radius[j];
                const double radsum = radi + g.radj;
                if (g.rsq < radsum * radsum) {
                    g.jj = jj;
                    g.j = j;
                    touching.push_back(g);
                }
            }

            // 2. geometry, stiffness, normal and cohesion forces: contact by
            //    contact independent (each contact's history is its own)
            const int nt = static_cast<int>(touching.size());
            for (int k = 0; k < nt; k++) {
                PairGeometry &g = touching[k];
                const int j = g.j;
                const int jtype = type[j];
                g.r = sqrt(g.rsq);
                g.rinv = 1.0 / g.r;
                g.en[0] = g.del[0] * g.rinv;
                g.en[1] = g.del[1] * g.rinv;
                g.en[2] = g.del[2] * g.rinv;
                const double mi = rmass[i], mj = rmass[j];
                double meff = mi * mj / (mi + mj);
                if (mask[i] & freeze_group_bit) meff = mj;
                if (mask[j] & freeze_group_bit) meff = mi;
                g.deltan = (radi + g.radj) - g.r;
                g.reff = radi * g.radj / (radi + g.radj);
                const double sqrtval = sqrt(g.reff * g.deltan);
                const double Y = hp.Yeff[itype][jtype];
                const double Sn = 2. * Y * sqrtval;
                const double St = 8. * hp.Geff[itype][jtype] * sqrtval;
                double kn = 4. / 3. * Y * sqrtval;
                double kt = St;
                const double beta = hp.betaeff[itype][jtype];
                const double gamman = -2. * sqrtFiveOverSix * beta * sqrt(Sn * meff);
                g.gammat = tangentialDamping ? -2. * sqrtFiveOverSix * beta * sqrt(St * meff) : 0.0;
                if (nktv2p != 1.0) {
                    kn /= nktv2p;
                    kt /= nktv2p;
                }
                g.kn = kn;
                g.kt = kt;

                int *const flag = &contact_flags[g.jj];
                double *const hist = &all_contact_hist[dnum * g.jj];
                const double enx = g.en[0], eny = g.en[1], enz = g.en[2];
                const double *vi = v[i], *vj = v[j], *wi = omega[i], *wj = omega[j];

                // surface model: relative velocities at the contact
                const double vr1 = vi[0] - vj[0], vr2 = vi[1] - vj[1], vr3 = vi[2] - vj[2];
                const double vn = vr1 * enx + vr2 * eny + vr3 * enz;
                const double vt1 = vr1 - vn * enx, vt2 = vr2 - vn * eny, vt3 = vr3 - vn * enz;
                const double cri = radi - 0.5 * g.deltan;
                const double crj = g.radj - 0.5 * g.deltan;
                const double wr1 = (cri * wi[0] + crj * wj[0]) * g.rinv;
                const double wr2 = (cri * wi[1] + crj * wj[1]) * g.rinv;
                const double wr3 = (cri * wi[2] + crj * wj[2]) * g.rinv;
                const double vtr1 = vt1 - (g.del[2] * wr2 - g.del[1] * wr3);
                const double vtr2 = vt2 - (g.del[0] * wr3 - g.del[2] * wr1);
                const double vtr3 = vt3 - (g.del[1] * wr1 - g.del[0] * wr2);

                // normal model: Hertz with damping
                *flag |= CONTACT_NORMAL_MODEL;
                double Fn = -gamman * vn + g.kn * g.deltan;
                if (limitForce && Fn < 0.0) Fn = 0.0;
                double dFi[3], dFj[3];
                dFi[0] = 0.0 + Fn * enx;
                dFi[1] = 0.0 + Fn * eny;
                dFi[2] = 0.0 + Fn * enz;
                dFj[0] = 0.0 + -dFi[0];
                dFj[1] = 0.0 + -dFi[1];
                dFj[2] = 0.0 + -dFi[2];

                // cohesion model: the deck's own, on this contact's data
                sd.i = i; sd.j = j; sd.itype = itype; sd.jtype = jtype;
                sd.radi = radi; sd.radj = g.radj; sd.radsum = radi + g.radj;
                sd.r = g.r; sd.rinv = g.rinv; sd.deltan = g.deltan; sd.kn = g.kn; sd.kt = g.kt;
                sd.en[0] = enx; sd.en[1] = eny; sd.en[2] = enz;
                sd.Fn = Fn;
                sd.contact_flags = flag;
                sd.contact_history = hist;
                ForceData fi, fj;
                for (int c = 0; c < 3; c++) { fi.delta_F[c] = dFi[c]; fj.delta_F[c] = dFj[c]; }
                cohesion.surfacesIntersect(sd, fi, fj);
                for (int c = 0; c < 3; c++) { g.dFi[c] = fi.delta_F[c]; g.dFj[c] = fj.delta_F[c]; }
                g.Fn = sd.Fn;
                g.vtr[0] = vtr1; g.vtr[1] = vtr2; g.vtr[2] = vtr3;
                g.cri = cri; g.crj = crj;
            }

            // 3. tangential and rolling forces, and the sums onto f and
            //    torque, in neighbour order
            for (int k = 0; k < nt; k++) {
                const PairGeometry &g = touching[k];
                const int j = g.j;
                const int jtype = type[j];
                int *const flag = &contact_flags[g.jj];
                double *const hist = &all_contact_hist[dnum * g.jj];
                const double enx = g.en[0], eny = g.en[1], enz = g.en[2];
                const double *wi = omega[i], *wj = omega[j];
                const double vtr1 = g.vtr[0], vtr2 = g.vtr[1], vtr3 = g.vtr[2];
                const double cri = g.cri, crj = g.crj;
                const double Fn = g.Fn;
                double dFi[3] = {g.dFi[0], g.dFi[1], g.dFi[2]}, dFj[3] = {g.dFj[0], g.dFj[1], g.dFj[2]};
                double dTi[3], dTj[3];
                ForceData fi, fj;

                // tangential model: history with Coulomb limit
                *flag |= CONTACT_TANGENTIAL_MODEL;
                double *const shear = hist;
                shear[0] += vtr1 * dt;
                shear[1] += vtr2 * dt;
                shear[2] += vtr3 * dt;
                const double rsht = shear[0] * enx + shear[1] * eny + shear[2] * enz;
                shear[0] -= rsht * enx;
                shear[1] -= rsht * eny;
                shear[2] -= rsht * enz;
                const double shrmag = sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
                const double kt = g.kt;
                double Ft1 = -(kt * shear[0]), Ft2 = -(kt * shear[1]), Ft3 = -(kt * shear[2]);
                const double Ft_shear = kt * shrmag;
                const double Ft_friction = hp.coeffFrict[itype][jtype] * fabs(Fn);
                if (Ft_shear > Ft_friction) {
                    if (shrmag != 0.0) {
                        const double ratio = Ft_friction / Ft_shear;
                        Ft1 *= ratio; Ft2 *= ratio; Ft3 *= ratio;
                        shear[0] = -Ft1 / kt;
                        shear[1] = -Ft2 / kt;
                        shear[2] = -Ft3 / kt;
                    } else Ft1 = Ft2 = Ft3 = 0.0;
                } else {
                    Ft1 -= (g.gammat * vtr1);
                    Ft2 -= (g.gammat * vtr2);
                    Ft3 -= (g.gammat * vtr3);
                }
                const double tor1 = eny * Ft3 - enz * Ft2;
                const double tor2 = enz * Ft1 - enx * Ft3;
                const double tor3 = enx * Ft2 - eny * Ft1;
                dFi[0] += Ft1; dFi[1] += Ft2; dFi[2] += Ft3;
                dFj[0] += -Ft1; dFj[1] += -Ft2; dFj[2] += -Ft3;
                dTi[0] = 0.0 + -cri * tor1;
                dTi[1] = 0.0 + -cri * tor2;
                dTi[2] = 0.0 + -cri * tor3;
                dTj[0] = 0.0 + -crj * tor1;
                dTj[1] = 0.0 + -crj * tor2;
                dTj[2] = 0.0 + -crj * tor3;

                // rolling model cdt: constant directional torque
                if (ROLLING == ROLLING_CDT) {
                    const double rmu = coeffRollFrict[itype][jtype];
                    double r_torque[3] = {0.0, 0.0, 0.0};
                    const double wroll[3] = {wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]};
                    const double wrollmag = sqrt(wroll[0] * wroll[0] + wroll[1] * wroll[1] + wroll[2] * wroll[2]);
                    if (wrollmag > 0.) {
                        const double s = rmu * g.kn * g.deltan * g.reff / wrollmag;
                        r_torque[0] = wroll[0] * s;
                        r_torque[1] = wroll[1] * s;
                        r_torque[2] = wroll[2] * s;
                        const double dot = r_torque[0] * enx + r_torque[1] * eny + r_torque[2] * enz;
                        const double n0 = enx * dot, n1 = eny * dot, n2 = enz * dot;
                        r_torque[0] = r_torque[0] - n0;
                        r_torque[1] = r_torque[1] - n1;
                        r_torque[2] = r_torque[2] - n2;
                    }
                    dTi[0] -= r_torque[0]; dTi[1] -= r_torque[1]; dTi[2] -= r_torque[2];
                    dTj[0] += r_torque[0]; dTj[1] += r_torque[1]; dTj[2] += r_torque[2];
                }
                for (int c = 0; c < 3; c++) {
                    fi.delta_F[c] = dFi[c]; fi.delta_torque[c] = dTi[c];
                    fj.delta_F[c] = dFj[c]; fj.delta_torque[c] = dTj[c];
                }
                cohesion.endSurfacesIntersect(sd, fi, fj);

                const double relax_i = pg->relax(i);
                for (int c = 0; c < 3; c++) {
                    f[i][c] += relax_i * fi.delta_F[c];
                    torque[i][c] += relax_i * fi.delta_torque[c];
                }
                if (newton_pair || j < nlocal) {
                    const double relax_j = pg->relax(j);
                    for (int c = 0; c < 3; c++) {
                        f[j][c] += relax_j * fj.delta_F[c];
                        torque[j][c] += relax_j * fj.delta_torque[c];
                    }
                }
            }
        }
    }
};

/// Registers the deck family's variants of one cohesion model (rolling off
/// and cdt): the fused kernel for pairs, FlatContactModel for walls.
template<int COHESION>
void registerFusedDeckVariants()
{
#if FT4_OPTIMISED_KERNELS
    typedef GranStyle<HERTZ, TANGENTIAL_HISTORY, COHESION, ROLLING_OFF, SURFACE_DEFAULT> Off;
    typedef GranStyle<HERTZ, TANGENTIAL_HISTORY, COHESION, ROLLING_CDT, SURFACE_DEFAULT> Cdt;
    PairStyles::Factory::instance().addStyle("gran", static_cast<int>(Off::HASHCODE), &createPair<FusedPair<COHESION, ROLLING_OFF> >);
    PairStyles::Factory::instance().addStyle("gran", static_cast<int>(Cdt::HASHCODE), &createPair<FusedPair<COHESION, ROLLING_CDT> >);
    registerWallVariant<HERTZ, TANGENTIAL_HISTORY, COHESION, ROLLING_OFF, SURFACE_DEFAULT>();
    registerWallVariant<HERTZ, TANGENTIAL_HISTORY, COHESION, ROLLING_CDT, SURFACE_DEFAULT>();
#else
    registerDeckVariants<COHESION>();
#endif
}

} // namespace FT4Plugin

#endif
