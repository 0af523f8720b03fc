// SandContact: contacts between sand grains and their fragments, with the wet bonds of the
// crushing (Suhr et al. 2024, Sec. 5) and a stress-free rest overlap. Part of surfindent.
// Licence: GPL-2.0-or-later (as YADE, which loads it).
#pragma once

#include <core/Dispatching.hpp>
#include <pkg/common/ElastMat.hpp>
#include <pkg/dem/FrictPhys.hpp>
#include <pkg/dem/HertzMindlin.hpp>
#include <pkg/dem/ScGeom.hpp>

namespace yade {

// clang-format off
class SandMat : public FrictMat {
public:
	virtual ~SandMat() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(SandMat,FrictMat,"Sand of a crushing: a :yref:`FrictMat` whose contacts with another SandMat follow :yref:`Law2_ScGeom_SandPhys_Sand` (made by :yref:`Ip2_SandMat_SandMat_SandPhys`); with any other FrictMat (steel) the scene's Hertz-Mindlin law applies, as for any FrictMat.",
		((Real,bondStrength,0,,"Strength of the wet bond between two touching grains [Pa]: the bond holds up to bondStrength*r² in tension and in shear (r the smaller radius; YADE's :yref:`CohFrictMat.normalCohesion` has the same meaning); 0: dry, no bonds. A contact is bonded if both materials have bondStrength > 0, with the smaller of the two.")),
		createIndex();
	);
	REGISTER_CLASS_INDEX(SandMat, FrictMat);
};
REGISTER_SERIALIZABLE(SandMat);

class SandPhys : public FrictPhys {
public:
	virtual ~SandPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(SandPhys,FrictPhys,"A contact between two :yref:`SandMat` bodies (:yref:`Law2_ScGeom_SandPhys_Sand`). :yref:`kn<NormShearPhys.kn>` and :yref:`ks<NormShearPhys.ks>` hold the current tangent stiffnesses (read by :yref:`GlobalStiffnessTimeStepper`).",
		((Real,knLinear,0,,"Linear normal stiffness 2*E1*R1*E2*R2/(E1*R1+E2*R2) [N/m] (that of YADE's cohesive-frictional law): the normal stiffness of the linear law, and of a bond in tension in both laws."))
		((Real,ksLinear,0,,"Linear shear stiffness [N/m], as YADE's cohesive-frictional law (2*E1*R1*nu1*E2*R2*nu2/(E1*R1*nu1+E2*R2*nu2))."))
		((Real,kno,0,,"Hertz's constant 4/3*E*sqrt(R*) [N/m^1.5] (E the effective modulus, R* the effective radius), as :yref:`MindlinPhys.kno`."))
		((Real,kso,0,,"Mindlin's constant 8*G*sqrt(R*) [N/m^1.5], as :yref:`MindlinPhys.kso`."))
		((Real,restOverlap,0,,"Overlap at which the contact carries no normal force [m], >= 0: the overlap it was found at when it formed (so that a fragment that replaces a broken grain inside the grain's volume starts without elastic energy). It shrinks by :yref:`releaseSpeed<Law2_ScGeom_SandPhys_Sand.releaseSpeed>` times the time step every step, so the overlap's elastic energy is released at a set pace, and it follows the overlap down when the contact is in tension without a bond (the bodies separate), never up."))
		((bool,bonded,false,,"Whether the wet bond holds. It breaks (for good) when the tension exceeds normalStrength or the shear force exceeds shearStrength plus friction. |yupdate|"))
		((Real,normalStrength,0,,"Tensile strength of the bond [N]."))
		((Real,shearStrength,0,,"Shear strength of the bond [N], added to the friction limit while the bond holds.")),
		createIndex();
	);
	REGISTER_CLASS_INDEX(SandPhys, FrictPhys);
};
REGISTER_SERIALIZABLE(SandPhys);

class DampedSandPhys : public SandPhys {
public:
	virtual ~DampedSandPhys() = default;
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(DampedSandPhys,SandPhys,"A :yref:`SandPhys` with the sand's normal restitution and a rolling resistance (made by :yref:`Ip2_SandMat_SandMat_DampedSandPhys`). :yref:`Law2_ScGeom_SandPhys_Sand` gives such a contact three things a SandPhys lacks: a normal viscous force of damping ratio :yref:`betan<DampedSandPhys.betan>`, a rolling moment (:yref:`momentBend<DampedSandPhys.momentBend>`) and a shear force that falls with the shear stiffness (so that a contact whose stiffness falls at a held force, e.g. Mindlin's k_s on unloading or a bond changing from tension to compression, does not return more elastic energy than it stored).",
		((Real,betan,0,,"Normal damping ratio [-]: the viscous normal force is 2 betan sqrt(m* kn) times the normal approach speed (m* the reduced mass, kn the tangent normal stiffness), from the restitution e_n as YADE's :yref:`Ip2_FrictMat_FrictMat_MindlinPhys` (Thornton et al. 2013) for Hertz, -ln(e_n)/sqrt(pi²+ln²(e_n)) for the linear law; 0: elastic."))
		((Real,rollingLimit,0,,"Lever of the rolling moment's cap [m]: eta*(R1+R2)/2 (eta :yref:`rollingResistance<Ip2_SandMat_SandMat_DampedSandPhys.rollingResistance>`); the moment is capped at rollingLimit times the elastic normal force; 0: free rolling."))
		((Real,rollingFactor,2.25,,"Rolling stiffness kr over kn rollingLimit² [-] (:yref:`rollingStiffnessFactor<Ip2_SandMat_SandMat_DampedSandPhys.rollingStiffnessFactor>`)."))
		((Vector3r,momentBend,Vector3r::Zero(),,"Rolling (bending) moment [N m], incremental: it grows by -kr times the relative rolling rotation, kr = rollingFactor kn rollingLimit² (kn the tangent normal stiffness; Ai et al. 2011, type C without its viscous part), and is applied as -momentBend on body 1 and +momentBend on body 2.")),
		createIndex();
	);
	REGISTER_CLASS_INDEX(DampedSandPhys, SandPhys);
};
REGISTER_SERIALIZABLE(DampedSandPhys);

class Ip2_SandMat_SandMat_SandPhys : public IPhysFunctor {
protected:
	void fill(SandPhys* phys, const SandMat* a, const SandMat* b, const ScGeom* geom) const;

public:
	void go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction) override;
	FUNCTOR2D(SandMat, SandMat);
	YADE_CLASS_BASE_DOC(Ip2_SandMat_SandMat_SandPhys,IPhysFunctor,"Makes the :yref:`SandPhys` of a new contact between two :yref:`SandMat` bodies: the stiffnesses of both laws from E, nu and the radii, the friction of the smaller friction angle, the bond (if both materials are wet) of strength bondStrength*r² (r the smaller radius), and the rest overlap: the overlap the contact is found at.");
};
REGISTER_SERIALIZABLE(Ip2_SandMat_SandMat_SandPhys);

class Ip2_SandMat_SandMat_DampedSandPhys : public Ip2_SandMat_SandMat_SandPhys {
public:
	void go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& interaction) override;
	FUNCTOR2D(SandMat, SandMat);
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_SandMat_SandMat_DampedSandPhys,Ip2_SandMat_SandMat_SandPhys,"Makes the :yref:`DampedSandPhys` of a new contact between two :yref:`SandMat` bodies: what :yref:`Ip2_SandMat_SandMat_SandPhys` sets, and the damping ratio of the restitution :yref:`en<Ip2_SandMat_SandMat_DampedSandPhys.en>` and the rolling resistance's lever.",
		((Real,en,1,,"Normal coefficient of restitution e_n of the sand-sand contacts [-], 0 < en <= 1 (1: elastic; Suhr et al. 2024, Table 2: 0.5 GB, 0.3 AT)."))
		((bool,hertz,true,,"Whether the contacts follow Hertz's law (:yref:`Law2_ScGeom_SandPhys_Sand.hertz`): selects the damping ratio's formula for en."))
		((Real,rollingResistance,0,,"Rolling resistance coefficient eta [-] (the moment's cap over the mean radius times the normal force), >= 0; 0: free rolling."))
		((Real,rollingStiffnessFactor,2.25,,"Rolling stiffness kr over kn (eta R_mean)² [-] (Ai et al. 2011: 2.25).")));
};
REGISTER_SERIALIZABLE(Ip2_SandMat_SandMat_DampedSandPhys);

class Law2_ScGeom_SandPhys_Sand : public LawFunctor {
private:
	// indices of this law's terms in scene->energy (found at the first add; not saved)
	int  frictionIx = -1, releaseIx = -1, bondBreakIx = -1, contactEndIx = -1, viscousIx = -1, rollingIx = -1, shearFallIx = -1;
	Real normalEnergy(const SandPhys* phys, Real d) const;
	void dampAndRoll(DampedSandPhys* phys, ScGeom* geom, Interaction* I, Real& Fn, Real kn);

public:
	bool     go(shared_ptr<IGeom>& geom, shared_ptr<IPhys>& phys, Interaction* interaction) override;
	py::dict elasticEnergies() const;
	FUNCTOR2D(ScGeom, SandPhys);
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_SandPhys_Sand,LawFunctor,"Contact law of sand grains and fragments (:yref:`SandPhys`), with the wet bonds of Suhr et al. (2024), Sec. 5 (\"very high cohesion\").\n\n"
		"The elastic overlap is d = penetrationDepth - :yref:`restOverlap<SandPhys.restOverlap>` (the rest overlap first shrunk by releaseSpeed*dt). In compression (d > 0) the normal force is Hertz's kno*d^1.5 (:yref:`hertz<Law2_ScGeom_SandPhys_Sand.hertz>`, the paper's Hertz-Mindlin, Table 2; shear stiffness Mindlin's kso*sqrt(d)) or linear, knLinear*d (shear stiffness ksLinear; YADE's :yref:`Law2_ScGeom6D_CohFrictPhys_CohesionMoment` without moments). In tension (d < 0) a bond pulls with knLinear*d up to normalStrength and then breaks; without a bond the force is zero and the rest overlap follows the overlap down. The shear force is incremental (rotated with the contact, as YADE's laws do) and limited by Coulomb's friction on the compressive normal force, plus shearStrength while the bond holds (exceeding that breaks the bond). The contact ends when the bodies no longer overlap and no bond holds. A :yref:`SandPhys` has no viscous damping (NewtonIntegrator's numerical damping takes the energy); a :yref:`DampedSandPhys` has (below).\n\n"
		"With :yref:`O.trackEnergy<Omega.trackEnergy>` the law adds to :yref:`O.energy<Omega.energy>`, summed over steps and contacts [J]: ``sand_friction`` (the friction's work where Coulomb's limit cuts the trial shear force: the limit times the slip, |Fs| (|Fs_trial| - |Fs|)/ks, as :yref:`Law2_ScGeom_FrictPhys_CundallStrack` books it), ``sand_release`` (the normal elastic energy the shrinking rest overlaps put into the contacts: E(overlap - rest after) - E(overlap - rest before), E the normal spring's energy; energy created by the model, not by a load), ``sand_bond_break`` (the elastic energy of a bond in tension when it breaks, knLinear d²/2) and ``sand_contact_end`` (the shear elastic energy |Fs|²/(2 ks) of a contact when it ends); a :yref:`DampedSandPhys` adds ``sand_viscous`` (the normal dashpot's work, -Fv vn dt), ``sand_rolling`` (the rolling moment's work at its cap, the cap times the rotation beyond it, |M| (|M_trial| - |M|)/kr, and the moment's elastic energy lost as kr changes) and ``sand_shear_stiffness`` (the shear elastic energy |Fs|²/(2 ks) lost as ks changes at a held force). :yref:`elasticEnergies<Law2_ScGeom_SandPhys_Sand.elasticEnergies>` gives the elastic energy stored in the scene's contacts now.\n\n"
		"A :yref:`DampedSandPhys` contact (:yref:`Ip2_SandMat_SandMat_DampedSandPhys`) also gets: a normal viscous force 2 betan sqrt(m* kn) times the approach speed (never pulling an unbonded contact; friction and rolling limits use the elastic normal force); a rolling moment (:yref:`momentBend<DampedSandPhys.momentBend>`); and a shear force (and rolling moment) that falls with its stiffness: where ks falls at a held force (Mindlin's kso sqrt(d) on unloading, a bond passing from tension, linear, to compression, Hertz), the incremental force is scaled by ks_new/ks_old, as a total-displacement law (F = ks u_s, e.g. LIGGGHTS' tangential history model) would have it on unloading, so that the contact never gives back more elastic energy than it stored.",
		((bool,hertz,false,,"Hertz-Mindlin elasticity in compression (the paper's); false: linear (YADE's cohesive-frictional law)."))
		((Real,releaseSpeed,0,,"Speed at which every contact's :yref:`restOverlap<SandPhys.restOverlap>` shrinks [m/s], >= 0: two overlapping fragments free to move part at about this speed (at most twice it, undamped), and pressed ones push their neighbours with a force that grows at k*releaseSpeed per second. 0: rest overlaps stay until the contact opens."))
		, /*ctor*/
		, /*py*/
		.def("elasticEnergies",&Law2_ScGeom_SandPhys_Sand::elasticEnergies,"The elastic energy stored now in the contacts of the current scene [J], as a dict: ``sand_normal``, ``sand_shear``, ``sand_bond``, ``sand_rolling_moment`` (:yref:`SandPhys`: the normal spring at the elastic overlap, |Fs|²/(2 ks), a bond in tension knLinear d²/2, a :yref:`DampedSandPhys`' rolling moment |M|²/(2 kr)), ``sand_steel_normal``, ``sand_steel_shear``, ``sand_steel_rolling_moment`` (:yref:`MindlinPhys` with a dynamic body: 2/5 kno u^2.5, |shearElastic|²/(2 ks), |momentBend|²/(2 kr) where kr > 0) and ``steel_normal``, ``steel_shear`` (MindlinPhys between bodies that are not dynamic, e.g. the plates' spheres).")
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_SandPhys_Sand);

class Law2_ScGeom_MindlinPhys_SandSteel : public LawFunctor {
private:
	int rollingIx = -1; // index of ``sand_steel_rolling`` in scene->energy (found at the first add; not saved)

public:
	bool go(shared_ptr<IGeom>& geom, shared_ptr<IPhys>& phys, Interaction* interaction) override;
	FUNCTOR2D(ScGeom, MindlinPhys);
	YADE_CLASS_BASE_DOC_ATTRS(Law2_ScGeom_MindlinPhys_SandSteel,LawFunctor,"Hertz-Mindlin contacts (:yref:`MindlinPhys`) of a crushing, with the rolling resistance of the damped sand contacts on the sand-steel ones.\n\n"
		"The forces are those of :yref:`mindlin<Law2_ScGeom_MindlinPhys_SandSteel.mindlin>` (a :yref:`Law2_ScGeom_MindlinPhys_Mindlin` without :yref:`includeMoment<Law2_ScGeom_MindlinPhys_Mindlin.includeMoment>`, which keeps its own energy sums). A contact with one dynamic body (a sand sphere of radius R on a steel sphere) then gets the rolling moment of :yref:`DampedSandPhys`: incremental in :yref:`momentBend<MindlinPhys.momentBend>`, growing by -kr times the relative rolling rotation (twisting left free), kr = rollingStiffnessFactor kn (eta R)² (kn Hertz's tangent normal stiffness, stored in :yref:`kr<RotStiffFrictPhys.kr>`), capped at eta R times the elastic normal force kno u^1.5, applied as -momentBend on body 1 and +momentBend on body 2 (Ai et al. 2011, type C without its viscous part). The lever is the sand sphere's radius, not the two radii's mean: against a much larger steel sphere (a flat plate in the limit) the rolling fragment's own size sets it, and for two equal sand spheres the two agree. Contacts between two bodies that are not dynamic (steel-steel) or two dynamic ones carry no moment.\n\n"
		"With :yref:`O.trackEnergy<Omega.trackEnergy>` it adds ``sand_steel_rolling`` to :yref:`O.energy<Omega.energy>` [J]: the moment's work at its cap, its elastic energy lost as kr changes (as ``sand_rolling`` of :yref:`Law2_ScGeom_SandPhys_Sand`), and the moment's elastic energy |M|²/(2 kr) when the contact ends. :yref:`Law2_ScGeom_SandPhys_Sand.elasticEnergies` counts the moment's elastic energy now as ``sand_steel_rolling_moment``.",
		((shared_ptr<LawFunctor>,mindlin,,,"The :yref:`Law2_ScGeom_MindlinPhys_Mindlin` that gives the forces (and books their energy)."))
		((Real,rollingResistance,0,,"Rolling resistance coefficient eta [-] of the sand-steel contacts (the moment's cap over the sand sphere's radius times the normal force), >= 0; 0: free rolling, the moment of a rolling contact set back to zero."))
		((Real,rollingStiffnessFactor,2.25,,"Rolling stiffness kr over kn (eta R)² [-] (Ai et al. 2011: 2.25)."))
	);
};
REGISTER_SERIALIZABLE(Law2_ScGeom_MindlinPhys_SandSteel);
// clang-format on

} // namespace yade
