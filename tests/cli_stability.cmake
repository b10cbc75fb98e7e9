# breach hydrostatics, gz and hrm on the bundled case and on meshes.
include(${CMAKE_CURRENT_LIST_DIR}/cli_common.cmake)

# Hydrostatics and GZ on the bundled case.
expect_status(0 ${BREACH} hydrostatics ${CASE} --equilibrium --json)
string(JSON resid GET "${last_out}" equilibrium residual_force_rel)
if(resid GREATER 1e-9)
  message(FATAL_ERROR "equilibrium residual ${resid}")
endif()
expect_status(0 ${BREACH} gz ${CASE} --heel-range 0:60:5 --csv ${WORK}/gz.csv --plot ${WORK}/gz.png --json)
string(JSON n LENGTH "${last_out}" points)
if(NOT n EQUAL 13 OR NOT EXISTS ${WORK}/gz.png OR NOT EXISTS ${WORK}/gz.csv)
  message(FATAL_ERROR "gz: ${n} points, or no plot/table")
endif()
expect_status(2 ${BREACH} gz ${CASE} --heel-range 0:200:5)
expect_text("${last_err}" "beyond 180")
# A wetted-surface mesh is valid only at its own waterline.
expect_status(0 ${BREACH} hydrostatics ${T01} --json)
string(JSON v GET "${last_out}" hydrostatics volume_m3)
if(v LESS 1.5682 OR v GREATER 1.5683)
  message(FATAL_ERROR "test01 volume ${v}")
endif()
expect_status(2 ${BREACH} hydrostatics ${T01} --heel 5)
expect_text("${last_err}" "valid only at that position")
# An open hull is refused with its name.
file(WRITE ${WORK}/open.gdf "open\n1 9.80665\n0 0\n2\n0 0 -1\n0 1 -1\n1 1 -1\n1 0 -1\n0 0 -1\n0 0 0\n0 1 0\n0 1 -1\n")
expect_status(2 ${BREACH} hydrostatics ${WORK}/open.gdf)
expect_text("${last_err}" "not closed")

# The Hull Reshaped Method on the bundled case; a bad case leaves no partial output.
expect_status(0 ${BREACH} hrm ${CASE} -o ${WORK}/damaged.vtp --json)
string(JSON passed GET "${last_out}" reshaped_mesh check_passed)
if(NOT passed OR NOT EXISTS ${WORK}/damaged.vtp OR NOT EXISTS ${WORK}/damaged-lid.vtp)
  message(FATAL_ERROR "hrm output missing or invalid: ${last_out}")
endif()
file(READ ${CASE} case_text)
string(REPLACE "solas_position_x_m = 85.0" "solas_position_x_m = 20.0" bad_text "${case_text}")
string(REPLACE "connects = [\"midship-wing-starboard\"]" "" bad_text "${bad_text}")
string(REPLACE "../../hulls/roro-170m.gdf" "${CMAKE_CURRENT_LIST_DIR}/../data/hulls/roro-170m.gdf" bad_text "${bad_text}")
file(WRITE ${WORK}/bad-damage.toml "${bad_text}")
expect_status(2 ${BREACH} hrm ${WORK}/bad-damage.toml -o ${WORK}/bad.vtp)
string(FIND "${last_err}" "reaches no compartment" pos)
if(pos EQUAL -1 OR EXISTS ${WORK}/bad.vtp)
  message(FATAL_ERROR "bad damage: ${last_err}")
endif()

# gz exits 1 when the IMO criteria fail (README: exit 1, a check failed): the bundled ro-ro with
# KG raised to 12.75 m has GM0 0.07 m (< 0.15 m) and says which criterion failed.
string(REPLACE "cog_m = [77.79, 0.0, 10.9]" "cog_m = [77.79, 0.0, 12.75]" high_kg "${case_text}")
string(REPLACE "../../hulls/roro-170m.gdf" "${CMAKE_CURRENT_LIST_DIR}/../data/hulls/roro-170m.gdf" high_kg "${high_kg}")
file(WRITE ${WORK}/high-kg.toml "${high_kg}")
expect_status(1 ${BREACH} gz ${WORK}/high-kg.toml --heel-range 0:60:5)
expect_text("${last_out}" "overall: FAIL")
expect_text("${last_err}" "criteria are not met (initial GM0")
