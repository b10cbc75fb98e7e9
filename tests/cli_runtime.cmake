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
