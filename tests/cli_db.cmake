# breach db build: the hydrodynamic database of a small damaged box barge (intact and damaged, 0
# and 5 deg heel), read back by xarray as a user would (tests/support/check_database.py), its
# 0 deg intact entry against a plain `breach bem` run, resume after SIGKILL, bad input (issue 15).
include(${CMAKE_CURRENT_LIST_DIR}/cli_common.cmake)
find_program(PY NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PY)
  find_program(PY python3 REQUIRED)
endif()
set(CHECK ${CMAKE_CURRENT_LIST_DIR}/support/check_database.py)

expect_status(0 ${BREACH} mesh generate box --length 20 --beam 10 --height 4 --panel-size 1 -o ${WORK}/barge.gdf)
set(case_text "[ship]
name = \"barge\"
mesh = \"barge.gdf\"
length_m = 20.0
beam_m = 10.0
depth_m = 4.0
draft_m = 2.0
mass_kg = 410000.0
cog_m = [0.0, 0.0, 1.5]
radii_of_gyration_m = [3.5, 6.0, 6.5]
reference_point_m = [0.0, 0.0, 2.0]
shell_thickness_m = 0.0

[[compartment]]
name = \"hold\"
box = { x_m = [-2.0, 2.0], y_m = [-5.0, 5.0], z_m = [0.0, 4.0] }
permeability = 1.0

[[opening]]
name = \"side\"
polygon_m = [[-1.0, -5.0, 0.5], [1.0, -5.0, 0.5], [1.0, -5.0, 1.5], [-1.0, -5.0, 1.5]]

[bem]
omega_rad_s = [0.4, 0.6, 0.8, 1.0, 1.2, 1.4]
headings_deg = [90.0, 180.0]
")
file(WRITE ${WORK}/case.toml "${case_text}
[database]
heel_deg = [0.0, 5.0]
refine = false
field_points_m = [[0.0, -40.0, 0.0]]
")
expect_status(0 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/ship.h5 --quiet)
expect_text("${last_err}" "db: wrote")
if(NOT EXISTS ${WORK}/ship.h5 OR EXISTS ${WORK}/ship.h5.parts)
  message(FATAL_ERROR "db build: expected ship.h5 and no parts folder left")
endif()
expect_status(0 ${BREACH} bem ${WORK}/case.toml --json --quiet)
file(WRITE ${WORK}/plain.json "${last_out}")
expect_status(0 ${PY} ${CHECK} ${WORK}/ship.h5 ${WORK}/plain.json)
expect_text("${last_out}" "check_database: ok")
# The field points: the case's one far from the hull and each damaged entry's flooded free
# surface (the hold's water), against the waterplane's area, the long-wave limit and a direct
# `breach bem --condition damaged` run at the damaged 0 deg entry's points.
execute_process(COMMAND ${PY} -c "
import sys, numpy as np, xarray as xr
ds = xr.open_dataset(sys.argv[1], engine='h5netcdf')
c = ds['condition'].attrs['names'].split(',').index('damaged')
h = int(np.argmin(np.abs(ds['heel'].values)))
n = int(ds['field_point_count'].values[c, h])
print('/'.join('%.17g,%.17g,%.17g' % tuple(p) for p in ds['field_point_position'].values[c, h, :n]), end='')
" ${WORK}/ship.h5 OUTPUT_VARIABLE damaged_points RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR damaged_points STREQUAL "")
  message(FATAL_ERROR "db build: no field points of the damaged 0 deg entry in ship.h5")
endif()
expect_status(0 ${BREACH} bem ${WORK}/case.toml --condition damaged --field "${damaged_points}" --json --quiet)
file(WRITE ${WORK}/damaged.json "${last_out}")
expect_status(0 ${PY} ${CHECK} ${WORK}/ship.h5 ${WORK}/plain.json --field ${WORK}/damaged.json)
expect_text("${last_out}" "check_database: ok")
# The GZ curve of each condition in the file, against the wall-sided box (exact while the deck edge
# and the bilge stay out of the water: intact tan(phi) < 2/5, damaged < 1.5/5):
# GZ = sin(phi) (GM + BM tan^2(phi) / 2); intact T = 2 m, BM = B^2 / (12 T), GM = T/2 + BM - KG;
# damaged by lost buoyancy (the 4 m hold over the full breadth) T' = 2.5 m, BM' = B^2 (L - l) / (12 L T).
execute_process(COMMAND ${PY} -c "
import math, sys
import numpy as np
import xarray as xr
ds = xr.open_dataset(sys.argv[1], engine='h5netcdf')
assert ds['gz'].dims == ('condition', 'gz_heel'), ds['gz'].dims
assert ds['gz'].attrs['units'] == 'm'
names = ds['condition'].attrs['names'].split(',')
L, B, l, KG = 20.0, 10.0, 4.0, 1.5
exact = {'intact': (2.0, B * B / 24.0, 0.4), 'damaged': (2.5, B * B * (L - l) / (12.0 * L * 2.0), 0.3)}
worst = 0.0
for c, name in enumerate(names):
    T, BM, limit = exact[name]
    GM = T / 2 + BM - KG
    for phi in ds['gz_heel'].values:
        if abs(math.tan(phi)) >= limit:
            continue
        want = math.sin(phi) * (GM + 0.5 * BM * math.tan(phi) ** 2)
        got = float(ds['gz'].values[c, list(ds['gz_heel'].values).index(phi)])
        worst = max(worst, abs(got - want))
        assert abs(got - want) < 1e-6, (name, math.degrees(phi), got, want)
print('gz ok, worst %.2e m' % worst)
" ${WORK}/ship.h5 RESULT_VARIABLE rc OUTPUT_VARIABLE gz_out ERROR_VARIABLE gz_err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "db build: the GZ curves in the file against the wall-sided box: ${gz_out}${gz_err}")
endif()
message(STATUS "${gz_out}")

# The damaged condition's waterplanes: the lid covers the intact part only (200 - 40 m^2; the
# compartment spans the full breadth, so its waterline shares the hull's: the lid once covered it),
# the flooded free surface is in the fluid domain (40 m^2).
expect_status(0 ${BREACH} hrm ${WORK}/case.toml -o ${WORK}/damaged.vtp --json)
string(JSON lid_area GET "${last_out}" lid area_m2)
string(JSON fs_area GET "${last_out}" free_surface area_m2)
if(lid_area LESS 159.999 OR lid_area GREATER 160.001 OR fs_area LESS 39.999 OR fs_area GREATER 40.001)
  message(FATAL_ERROR "damaged barge: lid ${lid_area} m^2 (expected 160), free surface ${fs_area} m^2 (expected 40)")
endif()

# breach db info: what the file holds, as text and JSON; a file that is not a database is named.
expect_status(0 ${BREACH} db info ${WORK}/ship.h5)
expect_text("${last_out}" "2 condition(s) x 2 heel(s) x 6 frequencies")
expect_text("${last_out}" "damaged")
expect_status(0 ${BREACH} db info ${WORK}/ship.h5 --json)
string(JSON n_entries LENGTH "${last_out}" entries)
string(JSON z_damaged GET "${last_out}" entries 2 z_m)
if(NOT n_entries EQUAL 4 OR z_damaged LESS 2.499 OR z_damaged GREATER 2.501)
  message(FATAL_ERROR "db info --json: ${n_entries} entries, damaged draft ${z_damaged} m (expected 4 and 2.5 m: lost buoyancy of 40 of 200 m^2)")
endif()
expect_status(2 ${BREACH} db info ${WORK}/case.toml)
expect_text("${last_err}" "not an HDF5 file")
execute_process(COMMAND head -c 4000 ${WORK}/ship.h5 OUTPUT_FILE ${WORK}/truncated.h5)
expect_status(2 ${BREACH} db info ${WORK}/truncated.h5)
expect_text("${last_err}" "truncated.h5")
expect_status(0 ${BREACH} bem ${WORK}/case.toml --omega 1 --quiet -o ${WORK}/plain.h5)
expect_status(2 ${BREACH} db info ${WORK}/plain.h5)
expect_text("${last_err}" "not a breach database")

# breach db plot: the five pictures (PNG signature), a heading not in the file named.
file(REMOVE_RECURSE ${WORK}/plots)
expect_status(0 ${BREACH} db plot ${WORK}/ship.h5 -o ${WORK}/plots --heading 90)
foreach(png added-mass damping excitation rao irf)
  file(READ ${WORK}/plots/${png}.png png_head LIMIT 8 HEX)
  if(NOT png_head STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "db plot: ${png}.png is not a PNG file (${png_head})")
  endif()
endforeach()
expect_status(2 ${BREACH} db plot ${WORK}/ship.h5 -o ${WORK}/plots --heading 45)
expect_text("${last_err}" "no heading of 45 deg (its headings: 90, 180 deg)")

# Frequency refinement (docs/database.md): the intact barge in beam seas on six frequencies
# 0.4-2.4 rad/s; the roll resonance near 1.35 rad/s gets frequencies added, each with its reason,
# and at the midpoints of the final intervals around the peak a plain `breach bem` run agrees with
# linear interpolation of the database within 2 % of the peak (tests/support/check_refinement.py).
string(REPLACE "omega_rad_s = [0.4, 0.6, 0.8, 1.0, 1.2, 1.4]" "omega_rad_s = [0.4, 0.8, 1.2, 1.6, 2.0, 2.4]" refine_text "${case_text}")
string(REPLACE "headings_deg = [90.0, 180.0]" "headings_deg = [90.0]" refine_text "${refine_text}")
file(WRITE ${WORK}/refine.toml "${refine_text}
[database]
heel_deg = [0.0]
conditions = [\"intact\"]
refine_max_added = 400
")
file(REMOVE_RECURSE ${WORK}/refined.h5 ${WORK}/refined.h5.parts)
expect_status(0 ${BREACH} db build ${WORK}/refine.toml -o ${WORK}/refined.h5 --quiet)
expect_text("${last_err}" "db: refinement added")
expect_status(0 ${PY} ${CMAKE_CURRENT_LIST_DIR}/support/check_refinement.py ${BREACH} ${WORK}/refine.toml ${WORK}/refined.h5)
expect_text("${last_out}" "check_refinement: ok")
expect_status(0 ${BREACH} db info ${WORK}/refined.h5 --json)
string(JSON n_added GET "${last_out}" omega_added)
string(JSON irf_b GET "${last_out}" entries 0 irf_check damping_error)
if(n_added LESS 1 OR irf_b LESS 0)
  message(FATAL_ERROR "db info --json: ${n_added} frequencies added, K(t) damping check ${irf_b}")
endif()
expect_status(0 ${BREACH} db info ${WORK}/refined.h5)
expect_text("${last_out}" "added by the refinement at peaks")

# breach db export: BEMIO, WAMIT and CSV for every condition and heel, read back with h5py and
# text parsers against the database (tests/support/check_exports.py) and the BEMIO structure
# against HydroChrono's sphere file; a heel or condition not in the file is named.
foreach(fmt bemio wamit csv)
  file(REMOVE_RECURSE ${WORK}/export-${fmt})
  expect_status(0 ${BREACH} db export ${WORK}/ship.h5 --format ${fmt} -o ${WORK}/export-${fmt})
  expect_text("${last_err}" "db export: ")
endforeach()
expect_status(0 ${PY} ${CMAKE_CURRENT_LIST_DIR}/support/check_exports.py ${WORK}/ship.h5 ${WORK}/export-bemio ${WORK}/export-wamit ${WORK}/export-csv
              ${CMAKE_CURRENT_LIST_DIR}/data/runtime/bemio-sphere.h5)
expect_text("${last_out}" "check_exports: ok")
# The exports as the runtime's database (issue 21: files from other codes): the intact barge in
# 0.3 m, 7 s beam waves from the BEMIO file (its scattering part) and from the WAMIT .1/.3 (the
# total excitation less the loads' own linear Froude-Krylov force) against the database itself
# (two heels, the BEMIO and WAMIT files one): the largest roll within 1 % (BEMIO) and 3 % (WAMIT:
# the panel method's Froude-Krylov on 1 m panels differs from the pressure integral's).
set(route_rolls "")
foreach(db ship.h5 export-bemio/intact_heel0.h5 export-wamit/intact_heel0.1)
  file(WRITE ${WORK}/sim-route.toml "${case_text}
[simulation]
duration_s = 60.0
database = \"${db}\"
condition = \"intact\"
wave_amplitude_m = 0.3
wave_period_s = 7.0
roll_damping_b1_nms = 2.0e5
")
  expect_status(0 ${BREACH} simulate ${WORK}/sim-route.toml --json -q)
  string(JSON roll GET "${last_out}" max_roll_deg)
  string(JSON notes GET "${last_out}" notes)
  list(APPEND route_rolls ${roll})
endforeach()
expect_text("${notes}" "WAMIT output")
expect_text("${notes}" "no heel axis")
expect_text("${notes}" "its C33 within")
list(GET route_rolls 0 roll_db)
list(GET route_rolls 1 roll_bemio)
list(GET route_rolls 2 roll_wamit)
execute_process(COMMAND ${PY} -c "import sys; d, b, w = map(float, sys.argv[1:4]); sys.exit(0 if abs(b - d) < 0.01 * d and abs(w - d) < 0.03 * d else 1)"
                ${roll_db} ${roll_bemio} ${roll_wamit} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate from the exports: largest roll ${roll_db} deg (database), ${roll_bemio} (BEMIO, 1 %), ${roll_wamit} (WAMIT, 3 %)")
endif()
# No mesh hash in another code's file: its heave stiffness must be this hull's (5 %).
file(MAKE_DIRECTORY ${WORK}/wamit-other)
foreach(ext 1 3)
  file(COPY ${WORK}/export-wamit/intact_heel0.${ext} DESTINATION ${WORK}/wamit-other)
endforeach()
file(STRINGS ${WORK}/export-wamit/intact_heel0.hst hst_lines)
set(hst_text "")
foreach(l IN LISTS hst_lines)
  if(l MATCHES "^ *3 +3 ")
    set(l "3 3 99.0")
  endif()
  string(APPEND hst_text "${l}\n")
endforeach()
file(WRITE ${WORK}/wamit-other/intact_heel0.hst "${hst_text}")
file(WRITE ${WORK}/sim-other-wamit.toml "${case_text}\n[simulation]\ndatabase = \"wamit-other/intact_heel0.1\"\ncondition = \"intact\"\n")
expect_status(2 ${BREACH} simulate ${WORK}/sim-other-wamit.toml)
expect_text("${last_err}" "its heave stiffness C33")
expect_text("${last_err}" "a file of another hull, draft or scale")
file(READ ${WORK}/export-wamit/intact_heel0.1 wamit_text)
file(WRITE ${WORK}/bad-wamit.1 "${wamit_text}7.0 3 3 oops 1.0\n")
string(REPLACE "export-wamit/intact_heel0.1" "bad-wamit.1" bad_route "${case_text}\n[simulation]\ndatabase = \"bad-wamit.1\"\n")
file(WRITE ${WORK}/sim-bad-wamit.toml "${bad_route}")
expect_status(2 ${BREACH} simulate ${WORK}/sim-bad-wamit.toml)
expect_text("${last_err}" "bad-wamit.1:")
expect_text("${last_err}" "found 'oops'")
expect_status(2 ${BREACH} db export ${WORK}/ship.h5 --format wamit -o ${WORK}/export-x --heel 3)
expect_text("${last_err}" "no heel of 3 deg (its heels: 0, 5 deg)")
expect_status(2 ${BREACH} db export ${WORK}/ship.h5 --format wamit -o ${WORK}/export-x --condition flooded)
expect_text("${last_err}" "no condition 'flooded' (the file holds: intact, damaged)")
expect_status(2 ${BREACH} db export ${WORK}/ship.h5 --format nemoh -o ${WORK}/export-x)
expect_text("${last_err}" "--format must be bemio, wamit or csv")

# Killed mid-build (SIGKILL after 2 s of about 6 s), the same command resumes from the parts and
# writes the same database bit for bit.
file(REMOVE_RECURSE ${WORK}/again.h5 ${WORK}/again.h5.parts)
execute_process(COMMAND timeout -s KILL 2 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/again.h5 --quiet RESULT_VARIABLE rc_kill OUTPUT_QUIET ERROR_QUIET)
if(rc_kill EQUAL 0)
  message(STATUS "db build finished before the kill: the resume is not exercised on this machine")
elseif(EXISTS ${WORK}/again.h5)
  message(FATAL_ERROR "db build killed: a database file appeared anyway")
endif()
expect_status(0 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/again.h5 --quiet)
expect_status(0 ${PY} ${CHECK} ${WORK}/again.h5 ${WORK}/plain.json ${WORK}/ship.h5)
expect_text("${last_out}" "every variable equals")

# Distributed over two MPI ranks (one thread each; the serial reference also one: the thread
# count moves the coefficients' last bits, which the state-space matrices amplify to 4e-12 of
# their peak), the same database:
# every variable within 1e-12 of its peak (tests/support/compare_databases.py; found 3e-16 for
# the coefficients, 5e-13 for the derived state-space figures). Then a distributed build stopped
# midway (SIGTERM to mpirun after 4 s) is completed by a plain rerun from the ranks' parts.
find_program(MPIRUN mpirun)
if(NOT MPIRUN)
  message(FATAL_ERROR "mpirun not found: tools/packages.txt installs openmpi-bin")
endif()
set(COMPARE ${CMAKE_CURRENT_LIST_DIR}/support/compare_databases.py)
expect_status(0 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/one-thread.h5 --quiet --threads 1)
expect_status(0 ${MPIRUN} --allow-run-as-root --oversubscribe -np 2 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/ranks.h5 --quiet --threads 1)
expect_text("${last_err}" "over 2 MPI ranks")
if(EXISTS ${WORK}/ranks.h5.parts)
  message(FATAL_ERROR "db build over MPI ranks left its parts folder")
endif()
expect_status(0 ${PY} ${COMPARE} ${WORK}/one-thread.h5 ${WORK}/ranks.h5 1e-12)
file(REMOVE_RECURSE ${WORK}/ranks2.h5 ${WORK}/ranks2.h5.parts)
execute_process(COMMAND timeout -s TERM 2.5 ${MPIRUN} --allow-run-as-root --oversubscribe -np 2 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/ranks2.h5 --quiet --threads 1
                RESULT_VARIABLE rc_term OUTPUT_QUIET ERROR_QUIET)
execute_process(COMMAND sleep 1)
if(rc_term EQUAL 0)
  message(STATUS "db build over MPI finished before the stop: its resume is not exercised on this machine")
elseif(EXISTS ${WORK}/ranks2.h5)
  # The stop came as the file was being written: it is renamed into place whole, so it must be
  # the complete database (a half-built one must never appear).
  expect_status(0 ${PY} ${COMPARE} ${WORK}/one-thread.h5 ${WORK}/ranks2.h5 1e-12)
  message(STATUS "db build over MPI was stopped as it wrote its file, which is complete: its resume is not exercised on this machine")
endif()
expect_status(0 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/ranks2.h5 --quiet --threads 1)
expect_status(0 ${PY} ${COMPARE} ${WORK}/one-thread.h5 ${WORK}/ranks2.h5 1e-12)

# Bad input: one message each, exit 2.
file(WRITE ${WORK}/bad-key.toml "${case_text}
[database]
heel_deg = [0.0, 5.0]
heels = [1.0]
")
expect_status(2 ${BREACH} db build ${WORK}/bad-key.toml -o ${WORK}/bad.h5)
expect_text("${last_err}" "heels")
file(WRITE ${WORK}/bad-refine.toml "${case_text}
[database]
refine_tolerance = 2.0
")
expect_status(2 ${BREACH} db build ${WORK}/bad-refine.toml -o ${WORK}/bad.h5)
expect_text("${last_err}" "refine_tolerance")
file(WRITE ${WORK}/bad-refine2.toml "${case_text}
[database]
refine = \"yes\"
")
expect_status(2 ${BREACH} db build ${WORK}/bad-refine2.toml -o ${WORK}/bad.h5)
expect_text("${last_err}" "expected true or false")
file(WRITE ${WORK}/bad-cond.toml "${case_text}
[database]
conditions = [\"intact\", \"damaged:nosuch\"]
")
expect_status(2 ${BREACH} db build ${WORK}/bad-cond.toml -o ${WORK}/bad.h5)
expect_text("${last_err}" "no shell opening 'nosuch'")
file(WRITE ${WORK}/bad-heel.toml "${case_text}
[database]
heel_deg = [5.0, 0.0]
")
expect_status(2 ${BREACH} db build ${WORK}/bad-heel.toml -o ${WORK}/bad.h5)
expect_text("${last_err}" "increasing heel angles")
expect_status(2 ${BREACH} db build ${WORK}/case.toml -o ${WORK}/ship.nc)
expect_text("${last_err}" "-o must name an .h5 file")

# The runtime reads the database (issue 21): radiation (Cummins, K(t) from the stored B at the
# database's step) and diffraction interpolated at the current heel; a database of another hull
# is refused by its mesh hash, an unknown condition names those the file has, a heel outside the
# database's is clamped to its end and said so.
file(WRITE ${WORK}/sim.toml "${case_text}
[simulation]
duration_s = 60.0
database = \"ship.h5\"
wave_amplitude_m = 0.3
wave_period_s = 7.0
roll_damping_b1_nms = 2.0e5
")
expect_status(0 ${BREACH} simulate ${WORK}/sim.toml --json -q)
string(JSON sim_outcome GET "${last_out}" outcome)
string(JSON sim_notes GET "${last_out}" notes)
string(JSON sim_dt GET "${last_out}" dt_s)
if(NOT sim_outcome STREQUAL "survived")
  message(FATAL_ERROR "simulate with the database: ${sim_outcome}")
endif()
expect_text("${sim_notes}" "radiation and diffraction from")
expect_text("${sim_notes}" "2 heel(s)")
file(WRITE ${WORK}/sim-outside.toml "${case_text}
[simulation]
duration_s = 20.0
database = \"ship.h5\"
initial_heel_deg = -3.0
condition = \"intact\"
")
expect_status(0 ${BREACH} simulate ${WORK}/sim-outside.toml --json -q)
string(JSON sim_reason GET "${last_out}" reason)
expect_text("${sim_reason}" "outside the database's heels")
file(WRITE ${WORK}/sim-cond.toml "${case_text}
[simulation]
database = \"ship.h5\"
database_condition = \"flooded\"
")
expect_status(2 ${BREACH} simulate ${WORK}/sim-cond.toml)
expect_text("${last_err}" "has no condition \"flooded\" (it has intact, damaged)")
expect_status(0 ${BREACH} mesh generate box --length 20 --beam 10 --height 4 --panel-size 0.5 -o ${WORK}/barge-fine.gdf)
string(REPLACE "mesh = \"barge.gdf\"" "mesh = \"barge-fine.gdf\"" fine_case "${case_text}")
file(WRITE ${WORK}/sim-other.toml "${fine_case}
[simulation]
database = \"ship.h5\"
")
expect_status(2 ${BREACH} simulate ${WORK}/sim-other.toml)
expect_text("${last_err}" "was built for another hull")
