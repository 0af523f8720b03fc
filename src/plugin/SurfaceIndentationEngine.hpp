// SurfaceIndentationEngine: plastic flow rule for a steel surface modelled as one layer of
// fixed spheres (Suhr et al. 2024, adapted from Capozza & Hanley 2022). Part of surfindent.
// Licence: GPL-2.0-or-later (as YADE, which loads it).
#pragma once

#include <core/PartialEngine.hpp>

namespace yade {

class SurfaceIndentationEngine : public PartialEngine {
private:
	// Set by postLoad (construction with keywords, O.load): check ids at the next step.
	bool idsNeedCheck = true;
	// plateVelocity last written to all spheres (NaN: not yet, e.g. after O.load)
	Vector3r appliedPlateVelocity = Vector3r(NaN, NaN, NaN);
	void checkScalars() const;
	void checkIds() const;
	void resetState();
	void keepBoundsMobile(const shared_ptr<Body>& b) const;
	bool colliderRanThisStep() const;

public:
	void action() override;
	virtual void postLoad(SurfaceIndentationEngine&);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(SurfaceIndentationEngine,PartialEngine,
		"Plastic flow rule of an indentable surface made of fixed spheres (one layer on a hexagonal grid), after Suhr et al. (2024), eqs. 7-9.\n\n"
		"Each step, after the contact forces and before NewtonIntegrator, for every sphere in :yref:`ids<PartialEngine.ids>`: the load is the component along :yref:`normal<SurfaceIndentationEngine.normal>` of the sphere's total force in the ForceContainer (the vector sum of its contact forces). If load > a_s*H the sphere yields and moves along the inward normal by dt times the fastest approach speed of its contact partners relative to the plate, (v_partner - plateVelocity).normal, or not at all if no partner approaches. No lateral motion, no area growth.\n\n"
		"The motion is given as a velocity that NewtonIntegrator integrates (so the contact laws see a moving sphere, not a teleported one): the engine sets the velocity of its spheres to plateVelocity plus their plastic flow speed every step. Move a plate through plateVelocity, not through its spheres' State.vel.\n\n"
		"Surface spheres must be non-dynamic spheres; the engine keeps a small sweep margin on their bounds so that their motion does not make the collider run more often. Deleted spheres are skipped. The recorded state is per position in ids and is saved with the scene; setting ids to a list of another length resets it.",
		((Real,hardness,NaN,,"Hardness H of the surface material [Pa]; must be > 0."))
		((Real,areaPerSphere,NaN,,"Area of surface per sphere a_s = plate area / number of spheres [m²]; must be > 0."))
		((Vector3r,normal,Vector3r(0,0,-1),,"Inward unit normal of the surface, along a coordinate axis: (0,0,-1) for a bottom plate with its free face up (load pushes spheres down), (0,0,1) for a top plate."))
		((Vector3r,plateVelocity,Vector3r::Zero(),,"Rigid velocity of the whole surface [m/s], e.g. of a moving top plate; approach speeds are taken relative to it."))
		((vector<Real>,plasticDisp,,Attr::readonly,"Plastic displacement of each sphere along the inward normal since the start, >= 0 [m], one per entry of ids."))
		((vector<int>,yieldFlags,,Attr::readonly,"Yield flag y_i of each sphere in the last step (1: load > a_s*H), one per entry of ids."))
		((vector<Real>,load,,Attr::readonly,"Inward normal load of each sphere in the last step, F_i.normal [N] (positive when pressed into the surface), one per entry of ids."))
		((int,numYielding,0,Attr::readonly,"Number of spheres that yielded in the last step."))
		((Real,indentationVolume,0,Attr::readonly,"Indentation volume I_V = a_s * sum(plasticDisp) [m³]."))
		((Real,yieldArea,0,Attr::readonly,"Yielding area A_y = a_s * numYielding [m²] in the last step."))
		((Real,plasticWork,0,Attr::readonly,"Work done by the loads on the plastic displacements, sum over steps and spheres of load*displacement [J]."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(SurfaceIndentationEngine);

} // namespace yade
