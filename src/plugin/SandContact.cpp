// SandContact: see the class documentation in the header.
// Licence: GPL-2.0-or-later (as YADE, which loads it).
#include "SandContact.hpp"

#include <core/Body.hpp>
#include <core/Interaction.hpp>
#include <core/Scene.hpp>
#include <core/Omega.hpp>
#include <core/State.hpp>
#include <lib/high-precision/Constants.hpp>

namespace yade {

YADE_PLUGIN((SandMat)(SandPhys)(DampedSandPhys)(Ip2_SandMat_SandMat_SandPhys)(Ip2_SandMat_SandMat_DampedSandPhys)(Law2_ScGeom_SandPhys_Sand)(
        Law2_ScGeom_MindlinPhys_SandSteel));

void Ip2_SandMat_SandMat_SandPhys::go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction)
{
	if (interaction->phys) return; // made once, when the contact forms
	shared_ptr<SandPhys> phys(new SandPhys());
	fill(phys.get(), static_cast<const SandMat*>(m1.get()), static_cast<const SandMat*>(m2.get()), static_cast<const ScGeom*>(interaction->geom.get()));
	interaction->phys = phys;
}

void Ip2_SandMat_SandMat_DampedSandPhys::go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction)
{
	if (interaction->phys) return;
	if (!(en > 0 && en <= 1)) throw std::invalid_argument("Ip2_SandMat_SandMat_DampedSandPhys: en must be in (0, 1]");
	if (!(rollingResistance >= 0)) throw std::invalid_argument("Ip2_SandMat_SandMat_DampedSandPhys: rollingResistance must be >= 0");
	shared_ptr<DampedSandPhys> phys(new DampedSandPhys());
	const ScGeom*              geom = static_cast<const ScGeom*>(interaction->geom.get());
	fill(phys.get(), static_cast<const SandMat*>(m1.get()), static_cast<const SandMat*>(m2.get()), geom);
	if (en < 1) {
		if (hertz) { // Thornton et al. (2013), Eqs. (B6)-(B7), as Ip2_FrictMat_FrictMat_MindlinPhys
			const Real h[10] = { -6.918798, -16.41105, 146.8049, -796.4559, 2928.711, -7206.864, 11494.29, -11342.18, 6276.757, -1489.915 };
			Real       poly  = 0;
			for (int k = 9; k >= 0; k--)
				poly = h[k] + en * poly;
			phys->betan = math::sqrt(1.0 / (1.0 - math::pow(1.0 + en, 2) * math::exp(en * poly)) - 1.0);
		} else { // a linear spring and dashpot
			const Real ln = math::log(en);
			phys->betan   = -ln / math::sqrt(Mathr::PI * Mathr::PI + ln * ln);
		}
	}
	const Real Ra       = geom->refR1 > 0 ? geom->refR1 : geom->refR2;
	const Real Rb       = geom->refR2 > 0 ? geom->refR2 : geom->refR1;
	phys->rollingLimit  = rollingResistance * (Ra + Rb) / 2;
	phys->rollingFactor = rollingStiffnessFactor;
	interaction->phys   = phys;
}

void Ip2_SandMat_SandMat_SandPhys::fill(SandPhys* phys, const SandMat* a, const SandMat* b, const ScGeom* geom) const
{
	const Real Ra = geom->refR1 > 0 ? geom->refR1 : geom->refR2;
	const Real Rb = geom->refR2 > 0 ? geom->refR2 : geom->refR1;
	const Real Ea = a->young, Eb = b->young, Va = a->poisson, Vb = b->poisson;
	// the linear stiffnesses of YADE's cohesive-frictional law (Ip2_CohFrictMat_CohFrictMat_CohFrictPhys)
	phys->knLinear = 2 * Ea * Ra * Eb * Rb / (Ea * Ra + Eb * Rb);
	phys->ksLinear = (Va > 0 && Vb > 0) ? 2 * Ea * Ra * Va * Eb * Rb * Vb / (Ea * Ra * Va + Eb * Rb * Vb) : 0;
	// Hertz's and Mindlin's constants, as Ip2_FrictMat_FrictMat_MindlinPhys
	const Real Ga    = Ea / (2 * (1 + Va));
	const Real Gb    = Eb / (2 * (1 + Vb));
	const Real Gstar = 1 / ((2 - Va) / Ga + (2 - Vb) / Gb);
	const Real Estar = Ea * Eb / ((1 - Va * Va) * Eb + (1 - Vb * Vb) * Ea);
	const Real Rstar = Ra * Rb / (Ra + Rb);
	phys->kno        = 4. / 3. * Estar * math::sqrt(Rstar);
	phys->kso        = 8 * Gstar * math::sqrt(Rstar);
	phys->tangensOfFrictionAngle = math::tan(math::min(a->frictionAngle, b->frictionAngle));
	const Real strength          = math::min(a->bondStrength, b->bondStrength);
	const Real r                 = math::min(Ra, Rb);
	phys->bonded                 = strength > 0;
	phys->normalStrength         = strength > 0 ? strength * r * r : 0;
	phys->shearStrength          = phys->normalStrength;
	phys->restOverlap            = math::max(Real(0), geom->penetrationDepth);
	phys->kn                     = phys->knLinear; // the law sets the tangent stiffnesses
	phys->ks                     = phys->ksLinear;
}

Real Law2_ScGeom_SandPhys_Sand::normalEnergy(const SandPhys* phys, Real d) const
{
	if (d <= 0) return 0;
	return hertz ? 0.4 * phys->kno * d * d * math::sqrt(d) : 0.5 * phys->knLinear * d * d;
}

namespace {
	// A held force F of a spring whose stiffness changes from kBefore to k: if k falls, F falls with it (F k/kBefore),
	// so that the spring never gives back more than it stored; the elastic energy F²/(2k) lost either way [J].
	Real followStiffness(Vector3r& F, Real kBefore, Real k)
	{
		if (kBefore <= 0 || k == kBefore) return 0;
		const Real before = F.squaredNorm() / (2 * kBefore);
		if (k < kBefore) F *= k / kBefore;
		return before - (k > 0 ? F.squaredNorm() / (2 * k) : 0);
	}

	// The rolling moment M of a contact (Ai et al. 2011, type C without its viscous part), one step: M follows its
	// stiffness from krBefore to kr, grows by -kr times the relative rolling rotation (twisting left free) and is
	// capped at maxM; the energy lost, at the cap and as kr changes [J].
	Real rollingStep(Vector3r& M, Real krBefore, Real kr, Real maxM, const ScGeom* geom, const State* s1, const State* s2, Real dt)
	{
		Real     lost = followStiffness(M, krBefore, kr);
		Vector3r rel  = geom->getRelAngVel(s1, s2, dt);
		rel -= geom->normal.dot(rel) * geom->normal;
		M -= kr * rel * dt;
		const Real m2 = M.squaredNorm();
		if (m2 > maxM * maxM) { // the cap turns the rest of the rotation: maxM times the rotation beyond it
			const Real m = math::sqrt(m2);
			if (kr > 0) lost += maxM * (m - maxM) / kr;
			M *= maxM / m;
		}
		return lost;
	}
}

void Law2_ScGeom_SandPhys_Sand::dampAndRoll(DampedSandPhys* phys, ScGeom* geom, Interaction* I, Real& Fn, Real knBefore)
{
	const bool   track = scene->trackEnergy;
	const Body*  b1    = Body::byId(I->getId1(), scene).get();
	const Body*  b2    = Body::byId(I->getId2(), scene).get();
	const State* s1    = b1->state.get();
	const State* s2    = b2->state.get();
	// normal viscous force, Fv > 0 pushing the bodies apart; an unbonded contact never pulls
	if (phys->betan > 0 && phys->kn > 0) {
		const Real     mass     = (b1->isDynamic() && b2->isDynamic()) ? s1->mass * s2->mass / (s1->mass + s2->mass)
		                                                               : (b1->isDynamic() ? s1->mass : s2->mass);
		const Vector3r shift2   = scene->isPeriodic ? scene->cell->intrShiftPos(I->cellDist) : Vector3r::Zero();
		const Vector3r shiftVel = scene->isPeriodic ? scene->cell->intrShiftVel(I->cellDist) : Vector3r::Zero();
		const Real     vn       = geom->normal.dot(geom->getIncidentVel(s1, s2, scene->dt, shift2, shiftVel, false)); // < 0 approaching
		Real           Fv       = -2 * phys->betan * math::sqrt(mass * phys->kn) * vn;
		if (!phys->bonded && Fn + Fv < 0) Fv = -Fn;
		Fn += Fv;
		if (track) scene->energy->add(-Fv * vn * scene->dt, "sand_viscous", viscousIx, false);
	}
	// rolling resistance: an incremental moment, capped at rollingLimit times the elastic normal force
	if (phys->rollingLimit > 0) {
		const Real lever2 = phys->rollingLimit * phys->rollingLimit;
		Vector3r&  M      = geom->rotate(phys->momentBend);
		const Real maxM   = phys->rollingLimit * math::max(Real(0), phys->normalForce.dot(geom->normal));
		const Real lost
		        = rollingStep(M, phys->rollingFactor * knBefore * lever2, phys->rollingFactor * phys->kn * lever2, maxM, geom, s1, s2, scene->dt);
		if (track && lost != 0) scene->energy->add(lost, "sand_rolling", rollingIx, false);
		scene->forces.addTorque(I->getId1(), -M);
		scene->forces.addTorque(I->getId2(), M);
	}
}

bool Law2_ScGeom_SandPhys_Sand::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	ScGeom*    geom    = static_cast<ScGeom*>(ig.get());
	SandPhys*  phys    = static_cast<SandPhys*>(ip.get());
	const Real overlap = geom->penetrationDepth;
	const bool track   = scene->trackEnergy;
	if (!phys->bonded && overlap < 0) { // apart, and no bond holds them
		if (track && phys->ks > 0) scene->energy->add(phys->shearForce.squaredNorm() / (2 * phys->ks), "sand_contact_end", contactEndIx, false);
		return false;
	}
	if (phys->restOverlap > 0) {
		const Real before = phys->restOverlap;
		phys->restOverlap = math::max(Real(0), phys->restOverlap - releaseSpeed * scene->dt);
		if (track && phys->restOverlap != before)
			scene->energy->add(
			        normalEnergy(phys, overlap - phys->restOverlap) - normalEnergy(phys, overlap - before), "sand_release", releaseIx, false);
	}
	const Real      d       = overlap - phys->restOverlap; // elastic overlap
	Real            Fn      = 0;                           // normal force, > 0 in compression
	DampedSandPhys* damped  = dynamic_cast<DampedSandPhys*>(phys);
	const Real      ksBefore = phys->ks, knBefore = phys->kn;
	if (d >= 0) {
		if (hertz) {
			const Real root = math::sqrt(d);
			Fn              = phys->kno * d * root;
			phys->kn        = 1.5 * phys->kno * root; // tangent stiffnesses, for the time stepper
			phys->ks        = phys->kso * root;
		} else {
			Fn       = phys->knLinear * d;
			phys->kn = phys->knLinear;
			phys->ks = phys->ksLinear;
		}
	} else {
		if (phys->bonded) {
			Fn = phys->knLinear * d;
			if (-Fn > phys->normalStrength) { // the bond breaks in tension
				phys->bonded = false;
				if (track) scene->energy->add(0.5 * phys->knLinear * d * d, "sand_bond_break", bondBreakIx, false);
			}
		}
		if (!phys->bonded) {
			Fn                = 0;
			phys->restOverlap = math::max(Real(0), overlap); // separating: the rest overlap follows
		}
		phys->kn = phys->bonded ? phys->knLinear : 0;
		phys->ks = phys->bonded ? phys->ksLinear : 0;
	}
	Vector3r& Fs = geom->rotate(phys->shearForce);
	if (damped) {
		const Real lost = followStiffness(Fs, ksBefore, phys->ks);
		if (track && lost != 0) scene->energy->add(lost, "sand_shear_stiffness", shearFallIx, false);
	}
	Fs -= phys->ks * geom->shearIncrement();
	const Real friction = math::max(Real(0), Fn) * phys->tangensOfFrictionAngle;
	Real       maxFs    = friction + (phys->bonded ? phys->shearStrength : 0);
	const Real fs2      = Fs.squaredNorm();
	if (fs2 > maxFs * maxFs) {
		if (phys->bonded) { // the bond breaks in shear; friction remains
			phys->bonded = false;
			maxFs        = friction;
		}
		// the friction's work: maxFs times the slip (|trial| - maxFs) / ks, as YADE's Cundall-Strack law books it
		const Real fs = math::sqrt(fs2);
		if (track && phys->ks > 0) scene->energy->add(maxFs * (fs - maxFs) / phys->ks, "sand_friction", frictionIx, false);
		Fs *= maxFs / fs;
	}
	phys->normalForce = Fn * geom->normal; // elastic: the friction's and the rolling moment's limits
	if (damped) dampAndRoll(damped, geom, I, Fn, knBefore);
	const Body::id_t id1   = I->getId1();
	const Body::id_t id2   = I->getId2();
	const Vector3r   shift = scene->isPeriodic ? scene->cell->intrShiftPos(I->cellDist) : Vector3r::Zero();
	applyForceAtContactPoint(
	        -Fn * geom->normal - Fs, geom->contactPoint, id1, Body::byId(id1, scene)->state->pos, id2, Body::byId(id2, scene)->state->pos + shift);
	return true;
}

bool Law2_ScGeom_MindlinPhys_SandSteel::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	if (!mindlin) throw std::runtime_error("Law2_ScGeom_MindlinPhys_SandSteel: mindlin is not set");
	if (!(rollingResistance >= 0)) throw std::invalid_argument("Law2_ScGeom_MindlinPhys_SandSteel: rollingResistance must be >= 0");
	MindlinPhys* phys     = static_cast<MindlinPhys*>(ip.get());
	const Real   krBefore = phys->kr;
	mindlin->scene        = scene; // the dispatcher sets only its own functors' scene
	const bool track      = scene->trackEnergy;
	if (!mindlin->go(ig, ip, I)) { // the contact ends: its moment's elastic energy goes with it
		if (track && krBefore > 0 && phys->momentBend != Vector3r::Zero())
			scene->energy->add(phys->momentBend.squaredNorm() / (2 * krBefore), "sand_steel_rolling", rollingIx, false);
		return false;
	}
	const Body* b1 = Body::byId(I->getId1(), scene).get();
	const Body* b2 = Body::byId(I->getId2(), scene).get();
	if (b1->isDynamic() == b2->isDynamic()) return true; // steel-steel (or two grains): no moment
	ScGeom*    geom  = static_cast<ScGeom*>(ig.get());
	const Real R     = b1->isDynamic() ? geom->refR1 : geom->refR2;
	const Real lever = rollingResistance * R;
	const Real kr    = rollingStiffnessFactor * phys->kn * lever * lever;
	const Real u     = math::max(Real(0), geom->penetrationDepth);
	Vector3r&  M     = geom->rotate(phys->momentBend);
	const Real lost  = rollingStep(M, krBefore, kr, lever * phys->kno * u * math::sqrt(u), geom, b1->state.get(), b2->state.get(), scene->dt);
	phys->kr         = kr;
	if (track && lost != 0) scene->energy->add(lost, "sand_steel_rolling", rollingIx, false);
	if (M != Vector3r::Zero()) {
		scene->forces.addTorque(I->getId1(), -M);
		scene->forces.addTorque(I->getId2(), M);
	}
	return true;
}

py::dict Law2_ScGeom_SandPhys_Sand::elasticEnergies() const
{
	const shared_ptr<Scene> sc = Omega::instance().getScene();
	Real sandNormal = 0, sandShear = 0, sandBond = 0, sandRolling = 0, mixedNormal = 0, mixedShear = 0, mixedRolling = 0, steelNormal = 0,
	     steelShear = 0;
	for (const auto& I : *sc->interactions) {
		if (!I->isReal()) continue;
		const ScGeom* geom = dynamic_cast<const ScGeom*>(I->geom.get());
		if (!geom) continue;
		if (const SandPhys* p = dynamic_cast<const SandPhys*>(I->phys.get())) {
			const Real d = geom->penetrationDepth - p->restOverlap;
			if (d > 0) sandNormal += normalEnergy(p, d);
			else if (p->bonded) sandBond += 0.5 * p->knLinear * d * d;
			if (p->ks > 0) sandShear += p->shearForce.squaredNorm() / (2 * p->ks);
			if (const DampedSandPhys* q = dynamic_cast<const DampedSandPhys*>(p)) {
				const Real kr = q->rollingFactor * q->kn * q->rollingLimit * q->rollingLimit;
				if (kr > 0) sandRolling += q->momentBend.squaredNorm() / (2 * kr);
			}
		} else if (const MindlinPhys* m = dynamic_cast<const MindlinPhys*>(I->phys.get())) {
			const Real u      = math::max(Real(0), geom->penetrationDepth);
			const Real normal = 0.4 * m->kno * u * u * math::sqrt(u);
			const Real shear  = m->ks > 0 ? m->shearElastic.squaredNorm() / (2 * m->ks) : 0;
			const bool sand   = Body::byId(I->getId1(), sc)->isDynamic() || Body::byId(I->getId2(), sc)->isDynamic();
			(sand ? mixedNormal : steelNormal) += normal;
			(sand ? mixedShear : steelShear) += shear;
			if (sand && m->kr > 0) mixedRolling += m->momentBend.squaredNorm() / (2 * m->kr);
		}
	}
	py::dict out;
	out["sand_normal"]       = sandNormal;
	out["sand_shear"]        = sandShear;
	out["sand_bond"]         = sandBond;
	out["sand_rolling_moment"] = sandRolling;
	out["sand_steel_normal"] = mixedNormal;
	out["sand_steel_shear"]  = mixedShear;
	out["sand_steel_rolling_moment"] = mixedRolling;
	out["steel_normal"]      = steelNormal;
	out["steel_shear"]       = steelShear;
	return out;
}

} // namespace yade
