"""Models read from OpenSim 4 files (.osim), chapter IV's 3D model.

  elements         the frozen dataclasses a model file is read into
  arrays           per-entry parameter arrays (validated, read-only)
  reader           ``read_osim``, ``OsimFileError`` (file, line, element and name in every message)
  functions        Constant, LinearFunction and SimmSpline as OpenSim evaluates them
  kinematics       body poses, stations and velocities as CasADi expressions; welded coordinates
  dynamics         inverse dynamics (recursive Newton-Euler, eq 4.1) and the mass matrix
  joint_loads      the intersegmental loads transmitted across the joints (hip, knee outcomes)
  paths            muscle-path lengths from the path points (exact geometry)
  path_fits        polynomial fits of the path lengths (eq 4.11), made once per model file and cached
  pennated_muscle  the pennated Hill-type muscle, eqs 4.6-4.10
  ground_contact   eight contact points per foot, eqs 4.2-4.5
  passive_moments  range-of-motion springs and the prosthetic joints (section 4.2.1)
  modifications    chapter IV's changes to Hamner's model
  gait3d           the assembled model: implicit dynamics f(x, xdot, u, p) = 0 and outputs
  gait3d_interface what the collocation core reads from it (model.interface.CollocationSpec)
  standing         static standing of the 3D model
  gait_guess       initial guesses of the states from joint angles
  reference_gait3d the tracking reference of the 3D gait problem (eq 4.14b)
OpenSim itself is never imported: it is the reference the tests compare with
(tools/opensim_reference/)."""
