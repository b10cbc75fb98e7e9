# breach decay: a simulated decay and its fit (the model's B1, B2 and C come back), bad input.
include(${CMAKE_CURRENT_LIST_DIR}/cli_common.cmake)

# I + A44 = 2.4e9 kg m^2, C = 4.86e8 N m/rad (w0 = 0.45 rad/s), B1 = 4.32e7 N m s (2 % of
# critical), B2 = 2.4e8 N m s^2, released from 25 deg.
expect_status(0 ${BREACH} decay simulate --inertia 2.4e9 --stiffness 4.86e8 --b1 4.32e7 --b2 2.4e8 --phi0-deg 25
              --duration 270 -o ${WORK}/decay.csv)
expect_status(0 ${BREACH} decay fit ${WORK}/decay.csv --inertia 2.4e9 --json)
string(JSON b1 GET "${last_out}" ode b1_nms)
string(JSON b2 GET "${last_out}" ode b2_nms2)
string(JSON c GET "${last_out}" ode stiffness_nm)
string(JSON fb1 GET "${last_out}" froude b1_nms)
string(JSON swings GET "${last_out}" froude half_swings)
# The fit of the equation within 0.1 % (B1), 1 % (B2), 0.01 % (C); Froude's B1 within 0.1 %.
if(b1 LESS 4.3157e7 OR b1 GREATER 4.3243e7 OR b2 LESS 2.376e8 OR b2 GREATER 2.424e8 OR c LESS 4.8595e8 OR
   c GREATER 4.8605e8 OR fb1 LESS 4.3157e7 OR fb1 GREATER 4.3243e7)
  message(FATAL_ERROR "decay fit of the simulated decay: B1 ${b1} (4.32e7), B2 ${b2} (2.4e8), C ${c} (4.86e8), Froude B1 ${fb1}")
endif()
if(NOT swings EQUAL 38)
  message(FATAL_ERROR "decay fit: ${swings} half swings, expected 38")
endif()
# The printed table names both methods and the equivalent linear damping.
expect_status(0 ${BREACH} decay fit ${WORK}/decay.csv --inertia 2.4e9)
expect_text("${last_out}" "Froude energy")
expect_text("${last_out}" "ODE least squares")
expect_text("${last_out}" "B_eq")
# Bad input: one message naming the file and line, exit 2.
file(WRITE ${WORK}/bad.csv "t_s,roll_deg\n0,25\n0.05,abc\n")
expect_status(2 ${BREACH} decay fit ${WORK}/bad.csv --inertia 2.4e9)
expect_text("${last_err}" "bad.csv:3:2")
expect_status(2 ${BREACH} decay fit ${WORK}/decay.csv --inertia -1)
expect_text("${last_err}" "inertia")
expect_status(2 ${BREACH} decay simulate --inertia 2.4e9 --stiffness 4.86e8 --dt 10 -o ${WORK}/x.csv)
expect_text("${last_err}" "too coarse for the natural period")

# breach simulate and breach ttc on a box barge with a side compartment opened below the
# waterline (40 x 12 x 6 m at 3 m draft, KG 4 m): in calm water with roll damping it floods and
# settles at the heel `breach hrm` gives for the same damage by lost buoyancy (an independent
# method: the equilibrium of the reshaped hydrostatics, no time integration).
find_program(PY NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
expect_status(0 ${BREACH} mesh generate box --length 40 --beam 12 --height 6 --panel-size 1 -o ${WORK}/barge.gdf)
set(barge_ship "[ship]\nname = \"barge\"\nmesh = \"barge.gdf\"\ndraft_m = 3.0\nmass_kg = 1476000.0\ncog_m = [0.0, 0.0, 4.0]\nradii_of_gyration_m = [4.5, 11.0, 11.0]\nreference_point_m = [0.0, 0.0, 3.0]\n")
set(barge_damage "[[compartment]]\nname = \"room\"\nbox = { x_m = [-4.0, 4.0], y_m = [-6.0, 0.0], z_m = [0.0, 6.0] }\npermeability = 1.0\n[[opening]]\nname = \"hole\"\nkind = \"shell\"\npolygon_m = [[-1.0, -6.0, 0.5], [1.0, -6.0, 0.5], [1.0, -6.0, 2.5], [-1.0, -6.0, 2.5]]\nconnects = [\"room\"]\n")
file(WRITE ${WORK}/barge.toml "${barge_ship}${barge_damage}[simulation]\nduration_s = 300.0\ndofs = [\"heave\", \"roll\", \"pitch\"]\nroll_damping_b1_nms = 1.5e7\n")
expect_status(0 ${BREACH} hrm ${WORK}/barge.toml -o ${WORK}/barge-damaged.vtp --json)
string(JSON hrm_heel GET "${last_out}" lost_buoyancy heel_deg)
expect_status(0 ${BREACH} simulate ${WORK}/barge.toml --json -q -o ${WORK}/barge-run.h5 --csv ${WORK}/barge-run.csv --plot ${WORK}/barge-run.png)
string(JSON outcome GET "${last_out}" outcome)
string(JSON heel GET "${last_out}" final_heel_deg)
string(JSON conservation GET "${last_out}" conservation_error)
string(JSON immersed GET "${last_out}" opening_first_immersed_s hole)
if(NOT outcome STREQUAL "survived")
  message(FATAL_ERROR "simulate barge: outcome ${outcome}, expected survived")
endif()
execute_process(COMMAND ${PY} -c "import sys; h, s, c = map(float, sys.argv[1:4]); sys.exit(0 if abs(h - s) < 0.05 and c < 1e-9 else 1)"
                ${hrm_heel} ${heel} ${conservation} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate barge: settled at heel ${heel} deg, the lost-buoyancy equilibrium is ${hrm_heel} deg (0.05 deg); water conserved to ${conservation}")
endif()
if(NOT immersed EQUAL 0)
  message(FATAL_ERROR "simulate barge: the hole is under water from the start, reported first immersed at ${immersed} s")
endif()
# The HDF5 time series read as a user would (xarray with h5netcdf): labelled by time, units on
# every variable, the floodwater per compartment, the outcome.
execute_process(COMMAND ${PY} -c "
import sys, xarray as xr
d = xr.open_dataset(sys.argv[1], engine='h5netcdf')
assert d['roll'].dims == ('time',) and d['roll'].attrs['units'] == 'rad', d['roll']
assert d['floodwater_volume'].dims == ('time', 'compartment')
assert all('units' in d[v].attrs for v in d.data_vars), [v for v in d.data_vars if 'units' not in d[v].attrs]
assert d.attrs['outcome'] == 'survived'
assert float(d['time'][-1]) == 300.0
" ${WORK}/barge-run.h5 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate barge: the HDF5 time series does not read as expected with xarray: ${err}")
endif()
file(STRINGS ${WORK}/barge-run.csv header LIMIT_COUNT 3)
expect_text("${header}" "t_s,surge_m,sway_m,heave_m,roll_deg")
# The barge capsizes with its centre of gravity raised to 6.5 m (GM < 0 by far): ttc reports the
# time roll passes 30 deg, and a sweep over two wave amplitudes prints its table.
file(WRITE ${WORK}/tender.toml "${barge_ship}[simulation]\nduration_s = 120.0\ninitial_heel_deg = 1.0\nroll_damping_b1_nms = 1e6\n")
file(READ ${WORK}/tender.toml tender)
string(REPLACE "cog_m = [0.0, 0.0, 4.0]" "cog_m = [0.0, 0.0, 6.5]" tender "${tender}")
file(WRITE ${WORK}/tender.toml "${tender}")
expect_status(0 ${BREACH} ttc ${WORK}/tender.toml --json -q)
string(JSON outcome GET "${last_out}" outcome)
string(JSON ttc GET "${last_out}" ttc_s)
if(NOT outcome STREQUAL "capsized" OR ttc LESS 1 OR ttc GREATER 120)
  message(FATAL_ERROR "ttc tender barge: ${outcome} at ${ttc} s, expected a capsize within 120 s")
endif()
expect_status(0 ${BREACH} ttc ${WORK}/tender.toml --sweep amplitude=0.5,1.0 --duration 60 --threads 2 -q --csv ${WORK}/ttc.csv --plot ${WORK}/ttc.png)
expect_text("${last_out}" "P (95 % interval)")
expect_text("${last_out}" "capsized")
# Bad input: one message naming the file, line or key, exit 2.
file(WRITE ${WORK}/bad-key.toml "${barge_ship}[simulation]\nduration_s = 60.0\nwave_hieght_m = 2.0\n")
expect_status(2 ${BREACH} simulate ${WORK}/bad-key.toml)
expect_text("${last_err}" "wave_hieght_m")
file(WRITE ${WORK}/bad-dof.toml "${barge_ship}[simulation]\ndofs = [\"heave\", \"rol\"]\n")
expect_status(2 ${BREACH} simulate ${WORK}/bad-dof.toml)
expect_text("${last_err}" "\"rol\"")
file(WRITE ${WORK}/bad-sea.toml "${barge_ship}[simulation]\nwave = \"irregular\"\nhs_m = 2.0\n")
expect_status(2 ${BREACH} simulate ${WORK}/bad-sea.toml)
expect_text("${last_err}" "tp_s")
expect_status(2 ${BREACH} ttc ${WORK}/tender.toml --seeds 3)
expect_text("${last_err}" "irregular sea")
file(WRITE ${WORK}/not-db.toml "${barge_ship}[simulation]\ndatabase = \"barge.gdf\"\n")
expect_status(2 ${BREACH} simulate ${WORK}/not-db.toml)
expect_text("${last_err}" "barge.gdf")
file(WRITE ${WORK}/no-damage.toml "${barge_ship}[simulation]\ncondition = \"damaged\"\n")
expect_status(2 ${BREACH} simulate ${WORK}/no-damage.toml)
expect_text("${last_err}" "[[compartment]]")
expect_status(2 ${BREACH} simulate ${WORK}/barge.toml --duration 10 --heading 90 --amplitude 1 --period 0)
expect_text("${last_err}" "period")
# The same sweep over two MPI ranks (mpirun, one thread each) gives the same table as one process.
find_program(MPIRUN mpirun)
if(NOT MPIRUN)
  message(FATAL_ERROR "mpirun not found: tools/packages.txt installs openmpi-bin")
endif()
expect_status(0 ${BREACH} ttc ${WORK}/tender.toml --sweep amplitude=0.5,1.0 --sweep period=8,10 --duration 40 --json -q)
string(JSON single GET "${last_out}" cells)
expect_status(0 ${MPIRUN} --allow-run-as-root --oversubscribe -np 2 ${BREACH} ttc ${WORK}/tender.toml --sweep amplitude=0.5,1.0
              --sweep period=8,10 --duration 40 --json -q --threads 1)
string(JSON ranks GET "${last_out}" cells)
if(NOT single STREQUAL ranks)
  message(FATAL_ERROR "ttc sweep over 2 MPI ranks differs from one process:\n${ranks}\nagainst\n${single}")
endif()
# The same damage with the room's floodwater moved by a solver chosen by the filling: the
# shallow-water solver while the room is shallow, the multimodal method once it is deep (the
# switch reported); the barge still settles at the lost-buoyancy heel, the water conserved.
string(REPLACE "permeability = 1.0\n" "permeability = 1.0\nfloodwater = \"auto\"\n" barge_damage_sws "${barge_damage}")
file(WRITE ${WORK}/barge-sws.toml "${barge_ship}${barge_damage_sws}[simulation]\nduration_s = 300.0\ndofs = [\"heave\", \"roll\", \"pitch\"]\nroll_damping_b1_nms = 1.5e7\n")
expect_status(0 ${BREACH} simulate ${WORK}/barge-sws.toml --json -q)
string(JSON outcome GET "${last_out}" outcome)
string(JSON heel GET "${last_out}" final_heel_deg)
string(JSON conservation GET "${last_out}" conservation_error)
string(JSON events GET "${last_out}" floodwater_events)
string(JSON notes GET "${last_out}" notes)
if(NOT outcome STREQUAL "survived")
  message(FATAL_ERROR "simulate barge (floodwater by solver): outcome ${outcome}")
endif()
expect_text("${events}" "room: shallow-water solver -> multimodal")
expect_text("${notes}" "floodwater of room: the shallow-water solver while depth / breadth < 0.24")
execute_process(COMMAND ${PY} -c "import sys; h, s, c = map(float, sys.argv[1:4]); sys.exit(0 if abs(h - s) < 0.05 and c < 1e-9 else 1)"
                ${hrm_heel} ${heel} ${conservation} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate barge (floodwater by solver): settled at heel ${heel} deg, the lost-buoyancy equilibrium is ${hrm_heel} deg; water conserved to ${conservation}")
endif()
string(REPLACE "permeability = 1.0\n" "permeability = 1.0\nfloodwater = \"lump\"\nmodes = 4\n" barge_damage_bad "${barge_damage}")
file(WRITE ${WORK}/barge-bad-fw.toml "${barge_ship}${barge_damage_bad}")
expect_status(2 ${BREACH} simulate ${WORK}/barge-bad-fw.toml)
expect_text("${last_err}" "does not apply to floodwater = \"lump\"")

# A [[tank]] (shallow-water solver) in the case: the run carries it, says so, and survives; a tank
# without a floor is refused naming the key.
file(WRITE ${WORK}/tank.toml "${barge_ship}[[tank]]\nname = \"anti-roll\"\nfloor = { x_m = [-2.0, 2.0], y_m = [-5.5, 5.5], z_m = 5.0 }\ndepth_m = 0.5\n[simulation]\nduration_s = 30.0\ndofs = [\"roll\"]\ninitial_heel_deg = 3.0\n")
expect_status(0 ${BREACH} simulate ${WORK}/tank.toml --json -q)
string(JSON outcome GET "${last_out}" outcome)
string(JSON notes GET "${last_out}" notes)
if(NOT outcome STREQUAL "survived")
  message(FATAL_ERROR "simulate with a tank: ${outcome}")
endif()
expect_text("${notes}" "tank anti-roll")
expect_text("${notes}" "shallow-water solver")
file(WRITE ${WORK}/bad-tank.toml "${barge_ship}[[tank]]\nname = \"t\"\ndepth_m = 0.5\n")
expect_status(2 ${BREACH} simulate ${WORK}/bad-tank.toml)
expect_text("${last_err}" "floor")
# A deep tank (h/B = 0.33): the automatic choice takes the multimodal solver and says why; the
# linear model on request; bad keys are refused naming them.
file(WRITE ${WORK}/deep-tank.toml "${barge_ship}[[tank]]\nname = \"deep\"\nfloor = { x_m = [-1.0, 1.0], y_m = [-3.0, 3.0], z_m = 3.0 }\ndepth_m = 2.0\ndamping_ratio = 0.02\n[simulation]\nduration_s = 30.0\ndofs = [\"roll\"]\ninitial_heel_deg = 3.0\n")
expect_status(0 ${BREACH} simulate ${WORK}/deep-tank.toml --json -q)
string(JSON outcome GET "${last_out}" outcome)
string(JSON notes GET "${last_out}" notes)
if(NOT outcome STREQUAL "survived")
  message(FATAL_ERROR "simulate with a deep tank: ${outcome}")
endif()
expect_text("${notes}" "multimodal solver")
expect_text("${notes}" "chosen by the filling h/B = 0.333333 >= 0.24")
file(WRITE ${WORK}/linear-tank.toml "${barge_ship}[[tank]]\nname = \"deep\"\nfloor = { x_m = [-1.0, 1.0], y_m = [-3.0, 3.0], z_m = 3.0 }\ndepth_m = 2.0\nmodel = \"linear\"\nmodes = 4\n[simulation]\nduration_s = 10.0\ndofs = [\"roll\"]\ninitial_heel_deg = 3.0\n")
expect_status(0 ${BREACH} simulate ${WORK}/linear-tank.toml --json -q)
string(JSON notes GET "${last_out}" notes)
expect_text("${notes}" "4 modes across the tank (linear sloshing)")
foreach(bad "model = \"vof\"" "modes = 0" "damping_ratio = 1.5" "model = \"sws\"\nmodes = 4")
  file(WRITE ${WORK}/bad-tank2.toml "${barge_ship}[[tank]]\nfloor = { x_m = [-1.0, 1.0], y_m = [-3.0, 3.0], z_m = 3.0 }\ndepth_m = 2.0\n${bad}\n")
  expect_status(2 ${BREACH} simulate ${WORK}/bad-tank2.toml)
  expect_text("${last_err}" "bad-tank2.toml")
endforeach()

# A database from another code (issue 21): the BEMIO sphere of HydroChrono's decay test
# (../shared/reference/formats/bemio-sphere.h5, WAMIT coefficients) as the case's database, heave
# released 0.1 m above equilibrium: the heave decay meets HydroChrono's extremes (2 % of the
# release, 1 % in time; tests/support/check_sphere_decay.py); the output says where the data came
# from and that the file has no heel axis.
expect_status(0 ${BREACH} mesh generate sphere --radius 5 --centre 0 0 5 --panel-size 0.35 -o ${WORK}/sphere.gdf)
file(COPY ${CMAKE_CURRENT_LIST_DIR}/data/runtime/bemio-sphere.h5 DESTINATION ${WORK})
file(WRITE ${WORK}/sphere.toml "[ship]
name = \"sphere\"
mesh = \"sphere.gdf\"
draft_m = 5.0
displacement_m3 = 261.79938779914943
cog_m = [0.0, 0.0, 3.0]
radii_of_gyration_m = [2.0, 2.0, 2.0]
reference_point_m = [0.0, 0.0, 5.0]
[environment]
rho_kg_m3 = 1000.0
g_m_s2 = 9.81
[simulation]
duration_s = 20.0
time_step_s = 0.015
dofs = [\"heave\"]
initial_heave_m = 0.1
database = \"bemio-sphere.h5\"
")
expect_status(0 ${BREACH} simulate ${WORK}/sphere.toml --json -q --csv ${WORK}/sphere-run.csv)
string(JSON sphere_notes GET "${last_out}" notes)
expect_text("${sphere_notes}" "BEMIO file")
expect_text("${sphere_notes}" "no heel axis")
expect_status(0 ${PY} ${CMAKE_CURRENT_LIST_DIR}/support/check_sphere_decay.py ${WORK}/sphere-run.csv 0.1)
expect_text("${last_out}" "check_sphere_decay: ok")

# The bundled ro-ro with its starboard wing as a compartment of its own and floodwater = "auto":
# the SOLAS hole's violent inflow (about 300 m^3/s) goes to the shallow-water solver, the wing
# hands its water to the multimodal method as it fills (and, when the modes cannot carry the
# waves, back), and the run survives 60 s of the case's waves with the water conserved.
file(READ ${CASE} roro_text)
get_filename_component(hulls ${CMAKE_CURRENT_LIST_DIR}/../data/hulls ABSOLUTE)
string(REPLACE "\"../../hulls/" "\"${hulls}/" roro_text "${roro_text}")
string(REPLACE "permeability = 0.95\nconnected_to = [\"midship-centre\"]" "permeability = 0.95\nfloodwater = \"auto\"" roro_fw "${roro_text}")
if(roro_fw STREQUAL roro_text)
  message(FATAL_ERROR "the bundled case's wing compartment is not where this test expects it")
endif()
file(WRITE ${WORK}/roro-fw.toml "${roro_fw}")
expect_status(0 ${BREACH} simulate ${WORK}/roro-fw.toml --duration 60 --json -q)
string(JSON outcome GET "${last_out}" outcome)
string(JSON conservation GET "${last_out}" conservation_error)
string(JSON events GET "${last_out}" floodwater_events)
if(NOT outcome STREQUAL "survived")
  message(FATAL_ERROR "the ro-ro's wing by floodwater = auto: ${outcome}")
endif()
expect_text("${events}" "midship-wing-starboard: shallow-water solver -> multimodal")
execute_process(COMMAND ${PY} -c "import sys; sys.exit(0 if float(sys.argv[1]) < 1e-9 else 1)" ${conservation} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the ro-ro's wing by floodwater = auto: water conserved to ${conservation}")
endif()
