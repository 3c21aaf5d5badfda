# Reference passenger tyre 195/65 R15 (the size of seed 002's test cars), at 2.2 bar.
#
# Every figure below says where it comes from. Seed 002 does not publish its Table 1 values, so
# the structural figures are chosen to put the whole tyre in the envelopes a tyre engineer knows
# for this size (DESIGN section 5.1): vertical stiffness 180-250 kN/m, cornering stiffness
# 50-90 kN/rad at 4.5 kN, lateral relaxation length 0.3-0.6 m, dry peak friction 1.0-1.2.
# `parrt testrig` reports where this set lands (docs/tyre.md lists the figures).
name: reference 195/65 R15

structure:
  # hub-belt (sidewall) elements: in-plane and out-of-plane rigid-ring identifications of
  # passenger tyres (Zegelaar 1998, Maurice 2000) are 3e5-1.5e6 N/m laterally/longitudinally.
  K_sy: 2.2e5        # N/m; with K_sc and K_rx gives ~1.45e5 N/m lateral carcass stiffness at the contact
  K_sx: 1.2e6        # N/m; with K_st and K_rx gives ~4.6e5 N/m longitudinal carcass stiffness
  K_sc: 5.0e4        # N m/rad; ring roll: lateral compliance R^2/K_sc about 40 % of the total
  K_st: 1.0e5        # N m/rad; ring torsion: longitudinal compliance R^2/K_st ~ 1e-6 m/N
  K_sz: 7.6e5        # N/m; sidewall vertical, in series with K_rz gives 2.15e5 N/m
  K_sw: 1.2e4        # N m/rad; hub-belt yaw, in series with K_rt gives ~8.6 kN m/rad: smooth, concave Fy(alpha) up to 7.5 kN
  # residual (local belt) elements: about an order of magnitude above the sidewall ones (002 sec. 6.2)
  K_rz: 3.0e5        # N/m; footprint secant stiffness at 4.5 kN: 15 mm crown approach, 118-140 mm patch, mean pressure 1.06 x inflation
  K_rx: 3.0e6        # N/m
  K_rc: 2.0e4        # N m/rad; comparable to the foundation's own roll stiffness: half the tilt reaches the footprint
  K_rt: 3.0e4        # N m/rad
  # damping: about 5 % of critical for the ring modes on the sidewall, 10 % for the plate on the residual elements
  R_sy: 250.0        # N s/m; ~10 % of critical: the lateral ring mode is the one slip transients excite
  R_sx: 290.0        # N s/m
  R_sc: 12.5         # N m s/rad
  R_st: 25.0         # N m s/rad
  R_sz: 150.0        # N s/m
  R_sw: 3.5          # N m s/rad
  R_rz: 300.0        # N s/m
  R_rx: 245.0        # N s/m
  R_rc: 20.0         # N m s/rad
  R_rt: 0.9          # N m s/rad
  EJ: 0.4            # N m^2; equivalent beam: bending length (EJ/kW)^0.25 = 28 mm, raised edge pressure of radial footprints
  ring_mass: 7.0     # kg; belt, tread and half the sidewalls of a 195/65 R15 (tyre ~8.5 kg)
  ring_spin_inertia: 0.63   # kg m^2; ring_mass * R^2 with R = 0.30 m
  ring_tilt_inertia: 0.315  # kg m^2; half the spin inertia (thin ring)
  plate_mass: 0.5    # kg; tread and belt in the patch
  plate_yaw_inertia: 1.7e-3 # kg m^2; 0.5 kg over a 0.14 m x 0.145 m rectangle
  camber_reduction: 0.7      # the stiff belt keeps the contact path nearly straight: 30 % of the rigid-disc camber spin reaches the tread, camber stiffness ~1 N/N/rad as on radial tyres (docs/tyre.md)
  load_exponent: 0.3        # residual stiffness grows with patch length (~Fz^0.3 at constant pressure)
  pressure_exponent: 0.5    # sidewall stiffness of a membrane ~ sqrt(p) over the working range

compound:
  rho: 1150.0        # kg/m^3; carbon-black filled SBR/BR tread compound
  E_prime: 2.55e6    # Pa; effective tread storage modulus at 70 C and 100 Hz (seed 002): compound 3-5 MPa, softened by sipes and block edges; with the belt puts C_alpha at 85 kN/rad
  tan_delta: 0.20    # loss factor of a passenger tread at 70 C
  linearisation_frequency: 100.0  # Hz; seed 002 section 2.2

geometry:
  unloaded_radius: 0.317   # m; 15 in rim (381 mm) + 2 x 0.65 x 195 mm, halved
  tread_width: 0.145       # m; ~0.75 of the 195 mm section width
  crown_radius: 0.8        # m; transverse crown radius of a passenger tread
  tread_depth: 0.008       # m; new passenger tread
  land_ratio: 0.70         # rubber share of a summer/all-season pattern (30 % void)
  block_length: 0.025      # m; circumferential block pitch of a passenger pattern
  neighbour_coupling: 0.05 # undertread shear between neighbouring elements, 5 % of the element shear stiffness on the grid below
  coupling_pitch: 0.005    # m; the grid neighbour_coupling is given on (a finer grid couples its smaller elements more strongly)
  coupling_rows: 20

operating:
  inflation_pressure: 2.2e5  # Pa; placard pressure of a loaded saloon
  reference_pressure: 2.2e5  # Pa
  reference_load: 4500.0     # N; the middle load of seed 002's figures 5-6

grid:
  circumferential_pitch: 0.005  # m; seed 002's reference grid (DESIGN section 10)
  lateral_rows: 20
  shoulder_refinement: 0.5      # rows crowd at the shoulders, where pressure and wear change fastest
  trailing_substeps: 1          # trailing-edge brushes step with the rest; 8 converges calm-driving wear in the step at about 0.6 of the speed, while at this grid the step's error and the grid's nearly cancel (docs/tyre.md, Small slip)

friction:
  model: savkoor     # eq. 4 of seed 002, log base 10, speeds in m/s
  mu_0: 0.90         # static / low-speed friction of tread rubber on dry asphalt at 70 C
  mu_m: 1.20         # peak; puts the tyre's peak lateral friction at ~1.1
  v_m: 2.0           # m/s; speed of the peak on an asphalt micro-texture of 0.23 mm wavelength
  h: 0.35            # width of the bell, per decade of sliding speed
  p_0: 3.0e5         # Pa; mid-patch pressure on the rubber
  k_p: 0.08          # weak fall of friction with pressure

wear:
  model: energy_rate # local power law per unit of rubber area: depth rate k_w w^a_w of the frictional power density w (eq. 13 of seed 000; docs/tyre.md, Wear)
  k_w: 3.855e-11     # m s^-1 (W m^-2)^-a_w; seed 000 Table 6 (LFT block tests of a tread compound): 7.783e-5 mm^2/N with w in N/(mm s), depth rate in mm/s
  a_w: 1.1017        # seed 000 Table 6; ~0.06 g/km at 0.5 deg slip angle and 0.3 % drive slip, 20 m/s, 4.5 kN (docs/tyre.md)

footprint:
  model: foundation
  inflation_exponent: 0.5  # foundation modulus ~ sqrt(p): the crown is carried by the inflation pressure
