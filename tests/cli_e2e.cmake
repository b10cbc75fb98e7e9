# breach run end to end on a deliberately coarse case (issue 19): a 40 x 12 x 6 m box barge at 3 m
# draft (KG 4 m) with a full-breadth midship compartment (8 m long, keel to deck) opened by a side
# hole, through every stage (check, hydrostatics and GZ, the Hull Reshaped Method, the intact and
# damaged panel-method sweeps, the time domain, the report) in under 3 minutes. summary.json against
# the box's exact numbers: intact draft T = 3 m and GM = T/2 + B^2/(12 T) - KG = 1.5 m; damaged by
# lost buoyancy (the 8 m lost over the full breadth and depth) T' = T L / (L - l) = 3.75 m, upright,
# GM' = T'/2 + B^2 (L - l) / (12 L T) - KG = 1.075 m; in calm water the time domain floods it and
# it survives, upright at the end (the inflow's jet rolls it by about 1 deg on the way).
include(${CMAKE_CURRENT_LIST_DIR}/cli_common.cmake)
find_program(PY NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PY)
  find_program(PY python3 REQUIRED)
endif()
expect_status(0 ${BREACH} mesh generate box --length 40 --beam 12 --height 6 --panel-size 2 -o ${WORK}/box.gdf)
file(WRITE ${WORK}/box.toml "[ship]
name = \"box-barge\"
mesh = \"box.gdf\"
draft_m = 3.0
displacement_m3 = 1440.0
cog_m = [0.0, 0.0, 4.0]
radii_of_gyration_m = [4.5, 11.0, 11.0]
reference_point_m = [0.0, 0.0, 3.0]
shell_thickness_m = 0.0
[[compartment]]
name = \"midship\"
box = { x_m = [-4.0, 4.0], y_m = [-6.0, 6.0], z_m = [0.0, 6.0] }
permeability = 1.0
[[opening]]
name = \"hole\"
kind = \"shell\"
polygon_m = [[-1.0, -6.0, 0.5], [1.0, -6.0, 0.5], [1.0, -6.0, 2.5], [-1.0, -6.0, 2.5]]
connects = [\"midship\"]
[bem]
omega_rad_s = [0.6, 1.0, 1.4]
headings_deg = [90.0]
[database]
heel_deg = [0.0, 5.0]
refine = false
[simulation]
duration_s = 120.0
time_step_s = 0.1
dofs = [\"sway\", \"heave\", \"roll\"]
roll_damping_b1_nms = 1.5e7
")
string(TIMESTAMP t0 "%s")
expect_status(0 ${BREACH} run ${WORK}/box.toml -o ${WORK}/out)
string(TIMESTAMP t1 "%s")
file(READ ${WORK}/out/report.html first_report)
math(EXPR wall "${t1} - ${t0}")
if(wall GREATER 180)
  message(FATAL_ERROR "breach run on the coarse box barge took ${wall} s (the issue asks under 3 minutes)")
endif()
foreach(f report.html summary.json simulation.h5 simulation.png bem.h5 bem-damaged.h5 gz.png database.h5 database/added-mass.png database/rao.png)
  if(NOT EXISTS ${WORK}/out/${f})
    message(FATAL_ERROR "breach run on the box barge: ${f} missing from ${WORK}/out")
  endif()
endforeach()
execute_process(COMMAND ${PY} -c "
import json, sys
s = json.load(open(sys.argv[1]))
L, B, T, KG, l = 40.0, 12.0, 3.0, 4.0, 8.0
Td = T * L / (L - l)
exact = {
    ('intact', 'z_m'): (s['intact']['equilibrium']['z_m'], T, 1e-6),
    ('intact', 'GM_T'): (s['intact']['gm_t_m'], T / 2 + B * B / (12 * T) - KG, 1e-6),
    ('intact', 'heel'): (s['intact']['equilibrium']['heel_deg'], 0.0, 1e-6),
    ('damaged', 'z_m'): (s['damaged']['equilibrium']['z_m'], Td, 1e-6),
    ('damaged', 'heel'): (s['damaged']['equilibrium']['heel_deg'], 0.0, 1e-6),
    ('damaged', 'GM_T'): (s['damaged']['gm_t_m'], Td / 2 + B * B * (L - l) / (12 * L * T) - KG, 1e-6),
    ('displacement', 'kg'): (s['displacement_kg'], 1025.0 * L * B * T, 1e-3),
}
bad = [f'{k}: {v[0]} (exact {v[1]})' for k, v in exact.items() if abs(v[0] - v[1]) > v[2]]
td = s['time_domain']
if td['outcome'] != 'survived' or abs(td['final_heel_deg']) > 0.05 or td['max_roll_deg'] > 2.0:
    bad.append(f\"time domain: {td['outcome']}, final heel {td['final_heel_deg']} deg, largest roll {td['max_roll_deg']} deg\")
# The resonance stage: the hold's closed-tank transverse sloshing estimate (12 m across, Td deep).
import math
k = math.pi / B
w1 = math.sqrt(9.80665 * k * math.tanh(k * Td))
est = {e['name']: e['omega_rad_s'] for e in s.get('resonance', {}).get('estimates', [])}
if abs(est.get('sloshing, transverse, mode 1', 0.0) - w1) > 1e-9:
    bad.append(f'resonance estimates {est} (transverse sloshing exact {w1})')
if bad:
    print('; '.join(bad))
    sys.exit(1)
print('summary ok')
" ${WORK}/out/summary.json RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "breach run on the box barge: summary.json against the exact box numbers: ${out}${err}")
endif()
message(STATUS "breach run on the coarse box barge: ${wall} s; ${out}")
# Its damaged sweep on 2 m panels does not resolve the flow (asymmetric A, energy balance): the
# report says so among its warnings, as the run's stderr did.
file(READ ${WORK}/out/report.html box_html)
# The database's pictures, a curve per condition and heel (issue 15: breach run builds and plots it).
expect_text("${box_html}" "database/damping.png")
expect_text("${box_html}" "the damaged panel-method sweep: 3 of 3 frequencies fail their sanity checks")
expect_text("${box_html}" "Resonances of the flooded compartments")

# The report in a browser (headless Chromium, Debian's `chromium`): every picture loads (the
# report's own check writes "N of N" on its body and names any that does not), no script error
# on the console, and a screenshot of its first screen that is not blank
# (tests/support/check_screenshot.py decodes it).
find_program(CHROMIUM NAMES chromium chromium-browser)
if(NOT CHROMIUM)
  message(FATAL_ERROR "chromium is not installed (tools/packages.txt lists it; tools/quickstart.sh test installs it)")
endif()
set(browser ${CHROMIUM} --headless --no-sandbox --disable-gpu --user-data-dir=${WORK}/chromium-profile --window-size=1280,1000)
execute_process(COMMAND ${browser} --dump-dom file://${WORK}/out/report.html RESULT_VARIABLE rc OUTPUT_VARIABLE dom ERROR_VARIABLE browser_err TIMEOUT 120)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "chromium --dump-dom failed (${rc}): ${browser_err}")
endif()
string(REGEX MATCH "data-pictures-loaded=\"([0-9]+) of ([0-9]+)\"" loaded "${dom}")
if(NOT loaded OR NOT CMAKE_MATCH_1 EQUAL CMAKE_MATCH_2 OR CMAKE_MATCH_1 LESS 5)
  message(FATAL_ERROR "the report in Chromium: pictures loaded '${loaded}' (expected all, at least 5)")
endif()
if(dom MATCHES "id=\"missing-pictures\"")
  message(FATAL_ERROR "the report in Chromium names pictures that did not load")
endif()
file(REMOVE ${WORK}/report-screen.png)
execute_process(COMMAND ${browser} --enable-logging=stderr --v=0 --screenshot=${WORK}/report-screen.png file://${WORK}/out/report.html
                RESULT_VARIABLE rc OUTPUT_VARIABLE shot_out ERROR_VARIABLE shot_err TIMEOUT 120)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/report-screen.png)
  message(FATAL_ERROR "chromium --screenshot failed (${rc}): ${shot_err}")
endif()
if(shot_err MATCHES "Uncaught|CONSOLE\\(.*[Ee]rror")
  message(FATAL_ERROR "the report in Chromium: a script error on the console: ${shot_err}")
endif()
expect_status(0 ${PY} ${CMAKE_CURRENT_LIST_DIR}/support/check_screenshot.py ${WORK}/report-screen.png)
expect_text("${last_out}" "check_screenshot: ok")
message(STATUS "report in Chromium: ${loaded}; ${last_out}")

# A stage that fails midway (the time domain's database is missing): exit 2, the finished stages'
# files kept, and the report and summary.json written with the failure named in them.
file(READ ${WORK}/box.toml box_text)
file(WRITE ${WORK}/box-broken.toml "${box_text}database = \"missing.h5\"\n")
file(REMOVE_RECURSE ${WORK}/broken)
expect_status(2 ${BREACH} run ${WORK}/box-broken.toml -o ${WORK}/broken)
expect_text("${last_err}" "the stage 'time-domain simulation' failed")
expect_text("${last_err}" "missing.h5")
foreach(f bem.h5 bem-damaged.h5 gz.png report.html summary.json)
  if(NOT EXISTS ${WORK}/broken/${f})
    message(FATAL_ERROR "breach run with a failing stage: ${f} not kept or not written")
  endif()
endforeach()
file(READ ${WORK}/broken/report.html broken_html)
expect_text("${broken_html}" "id=\"failed-stage\"")
expect_text("${broken_html}" "The stage 'time-domain simulation' failed")
file(READ ${WORK}/broken/summary.json broken_summary)
string(JSON failed_stage GET "${broken_summary}" failed stage)
string(JSON damaged_z GET "${broken_summary}" damaged equilibrium z_m)
if(NOT failed_stage STREQUAL "time-domain simulation" OR damaged_z LESS 3.7499 OR damaged_z GREATER 3.7501)
  message(FATAL_ERROR "summary.json of the failed run: failed stage '${failed_stage}', damaged draft ${damaged_z} (the stages before it stand: 3.75 m)")
endif()

# Caching (issue 19): a second run with nothing changed (the case, the files it names and the
# program: run-fingerprint.json) recomputes nothing and says so, its outputs as they were; with
# --force every stage reruns, and the panel-method sweeps still take their frequencies from the
# caches beside their results (bem.h5.cache, bem-damaged.h5.cache, keyed by everything that decides
# their numbers); a change of the sea alone reruns only the time domain (and the TTC map).
file(READ ${WORK}/out/summary.json first_summary)
file(TIMESTAMP ${WORK}/out/report.html first_report_time "%s")
expect_status(0 ${BREACH} run ${WORK}/box.toml -o ${WORK}/out)
expect_text("${last_err}" "breach run: nothing changed since the run of")
expect_text("${last_err}" "nothing recomputed")
expect_text("${last_out}" "from the last run (nothing changed)")
file(READ ${WORK}/out/summary.json unchanged_summary)
file(TIMESTAMP ${WORK}/out/report.html unchanged_report_time "%s")
if(NOT unchanged_summary STREQUAL first_summary OR NOT unchanged_report_time STREQUAL first_report_time)
  message(FATAL_ERROR "breach run with nothing changed rewrote its outputs")
endif()
if(last_err MATCHES "bem:|time-domain simulation")
  message(FATAL_ERROR "breach run with nothing changed ran a stage:\n${last_err}")
endif()
expect_status(0 ${BREACH} run ${WORK}/box.toml -o ${WORK}/out --json)
string(JSON again_gm_json GET "${last_out}" damaged lost_buoyancy gm_t_m)
expect_status(0 ${BREACH} run ${WORK}/box.toml -o ${WORK}/out --force)
expect_text("${last_err}" "3 of 3 frequencies and the limits from the cache ${WORK}/out/bem.h5.cache")
expect_text("${last_err}" "from the cache ${WORK}/out/bem-damaged.h5.cache")
expect_text("${last_err}" "nothing to recompute")
file(READ ${WORK}/out/summary.json again_summary)
string(JSON again_gm GET "${again_summary}" damaged gm_t_m)
string(JSON again_roll GET "${again_summary}" time_domain max_roll_deg)
file(WRITE ${WORK}/box-waves.toml "${box_text}wave_amplitude_m = 0.5\nwave_period_s = 8.0\n")
file(GLOB before_waves_pictures ${WORK}/out/*.png)
file(TIMESTAMP ${WORK}/out/gz.png gz_time_before "%s")
file(TIMESTAMP ${WORK}/out/bem.h5 bem_time_before "%s")
expect_status(0 ${BREACH} run ${WORK}/box-waves.toml -o ${WORK}/out)
# Only the time domain reruns: the stages before it (made from the case outside [simulation] and
# its files) are taken whole from the last run's record, run-stages.json; not one of them runs,
# not even to read its cache, and their files stay as they were.
expect_text("${last_err}" "the stages before the time domain (hull check, stability, damage, panel-method sweeps, resonance, database) are current")
expect_text("${last_err}" "the time domain reruns")
if(last_err MATCHES "bem:|db:|resonance:|database .* is current")
  message(FATAL_ERROR "breach run with a new sea alone ran a stage before the time domain:\n${last_err}")
endif()
file(TIMESTAMP ${WORK}/out/gz.png gz_time_after "%s")
file(TIMESTAMP ${WORK}/out/bem.h5 bem_time_after "%s")
if(NOT gz_time_after STREQUAL gz_time_before OR NOT bem_time_after STREQUAL bem_time_before)
  message(FATAL_ERROR "breach run with a new sea alone rewrote gz.png or bem.h5")
endif()
expect_text("${last_out}" "the stages before the time domain from the last run (unchanged)")
file(READ ${WORK}/out/summary.json waves_summary)
# The kept stages' figures are in the new documents, the new case named.
string(JSON waves_gm GET "${waves_summary}" damaged gm_t_m)
string(JSON waves_case GET "${waves_summary}" case)
if(NOT waves_gm STREQUAL again_gm OR NOT waves_case STREQUAL "${WORK}/box-waves.toml")
  message(FATAL_ERROR "summary.json after the rerun with waves: damaged GM ${waves_gm} (was ${again_gm}), case ${waves_case}")
endif()
string(JSON waves_roll GET "${waves_summary}" time_domain max_roll_deg)
string(JSON waves_sea GET "${waves_summary}" time_domain sea)
expect_text("${waves_sea}" "amplitude 0.5 m")
if(waves_roll EQUAL again_roll)
  message(FATAL_ERROR "breach run with waves: the time domain did not rerun (largest roll ${waves_roll} deg as in calm water)")
endif()
# The TTC map: the sea's amplitude and period swept around the case's (x 0.5-2, x 0.8-1.2); its
# cell at the case's own sea is the time domain's run, so it must have its outcome; the picture
# and the report's table. (The calm first run drew none, and said so.)
expect_text("${first_report}" "TTC map: not drawn, the case's sea is calm")
execute_process(COMMAND ${PY} -c "
import json, sys
s = json.load(open(sys.argv[1]))
m, td = s['ttc_map'], s['time_domain']
bad = []
if m['axes'] != ['amplitude', 'period'] or m['amplitude'] != [0.25, 0.5, 0.75, 1.0] or [round(p, 9) for p in m['period']] != [6.4, 8.0, 9.6]:
    bad.append('axes %s %s %s' % (m['axes'], m['amplitude'], m['period']))
if len(m['cells']) != 12 or any(c['runs'] != 1 for c in m['cells']):
    bad.append('%d cells' % len(m['cells']))
own = [c for c in m['cells'] if c['amplitude'] == 0.5 and abs(c['period'] - 8.0) < 1e-9]
if len(own) != 1 or (own[0]['capsized'] == 1) != (td['outcome'] == 'capsized'):
    bad.append('the cell of the case sea %s against the time domain %s' % (own, td['outcome']))
if bad:
    print('; '.join(bad))
    sys.exit(1)
print('ttc map ok')
" ${WORK}/out/summary.json RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "breach run with waves: the TTC map in summary.json: ${out}${err}")
endif()
file(READ ${WORK}/out/report.html waves_report)
expect_text("${waves_report}" "<table id=\"ttc-map\">")
if(NOT EXISTS ${WORK}/out/ttc-map.png OR NOT EXISTS ${WORK}/out/ttc-map.csv)
  message(FATAL_ERROR "breach run with waves: no ttc-map.png / ttc-map.csv")
endif()
# The time domain fed from the record is the one fed from the stages themselves: --force reruns
# them (the sweeps from their caches) and the same sea gives the same time series, byte for byte.
file(READ ${WORK}/out/simulation.csv kept_series)
expect_status(0 ${BREACH} run ${WORK}/box-waves.toml -o ${WORK}/out --force)
expect_text("${last_err}" "3 of 3 frequencies and the limits from the cache ${WORK}/out/bem.h5.cache")
file(READ ${WORK}/out/simulation.csv forced_series)
if(NOT kept_series STREQUAL forced_series)
  message(FATAL_ERROR "breach run: the time series from the kept stages differs from the one after --force")
endif()
# A record of the earlier stages that cannot be read whole (cut short here) is not trusted: the
# stages run again (the sweeps from their caches) and write it anew.
file(WRITE ${WORK}/out/run-stages.json "{\"key\": \"")
file(WRITE ${WORK}/box-waves2.toml "${box_text}wave_amplitude_m = 0.6\nwave_period_s = 8.0\n")
expect_status(0 ${BREACH} run ${WORK}/box-waves2.toml -o ${WORK}/out)
expect_text("${last_err}" "3 of 3 frequencies and the limits from the cache ${WORK}/out/bem.h5.cache")
file(READ ${WORK}/out/run-stages.json stages_text)
string(JSON stages_check GET "${stages_text}" check_passed)
# A change that decides the sweeps' numbers (KG 4.2 m: the stiffness and the mass matrix) replaces
# both caches and says what differs.
string(REPLACE "cog_m = [0.0, 0.0, 4.0]" "cog_m = [0.0, 0.0, 4.2]" kg_text "${box_text}")
file(WRITE ${WORK}/box-kg.toml "${kg_text}")
expect_status(0 ${BREACH} run ${WORK}/box-kg.toml -o ${WORK}/out)
expect_text("${last_err}" "bem: the cache ${WORK}/out/bem.h5.cache holds another run (it differs in: hydrostatic_stiffness, mass_matrix): it is replaced")
# Another build of the program (here the same executable with one byte appended, which changes
# its bytes and nothing else) trusts neither the run's record nor the caches: code that may
# compute otherwise recomputes.
file(MAKE_DIRECTORY ${WORK}/other-build)
file(COPY ${BREACH} DESTINATION ${WORK}/other-build)
get_filename_component(breach_name ${BREACH} NAME)
file(APPEND ${WORK}/other-build/${breach_name} "x")
expect_status(0 ${WORK}/other-build/${breach_name} run ${WORK}/box-kg.toml -o ${WORK}/out)
if(last_err MATCHES "nothing changed")
  message(FATAL_ERROR "another build of breach took the last run's record as its own:\n${last_err}")
endif()
expect_text("${last_err}" "bem: the cache ${WORK}/out/bem.h5.cache holds another run (it differs in: program): it is replaced")
# The midship water moved by a floodwater solver chosen by the filling (issue 17): the run reruns
# only the time domain (the sweeps from their caches), the shallow-water solver hands the filling
# compartment to the multimodal method, and the report's warnings say the model switched.
string(REPLACE "permeability = 1.0\n" "permeability = 1.0\nfloodwater = \"auto\"\n" fw_text "${box_text}")
file(WRITE ${WORK}/box-fw.toml "${fw_text}")
expect_status(0 ${BREACH} run ${WORK}/box-fw.toml -o ${WORK}/out-fw)
file(READ ${WORK}/out-fw/summary.json fw_summary)
string(JSON fw_outcome GET "${fw_summary}" time_domain outcome)
string(JSON fw_events GET "${fw_summary}" time_domain floodwater_events)
if(NOT fw_outcome STREQUAL "survived")
  message(FATAL_ERROR "breach run with floodwater = auto: ${fw_outcome}")
endif()
expect_text("${fw_events}" "midship: shallow-water solver -> multimodal")
file(READ ${WORK}/out-fw/report.html fw_html)
expect_text("${fw_html}" "floodwater model switched at t = ")
