# breach run on the bundled case: the report, the pictures and the [bem] sweep.
include(${CMAKE_CURRENT_LIST_DIR}/cli_common.cmake)

# The main job on the bundled case, as JSON.
expect_status(0 ${BREACH} run -o ${WORK}/run --json)
string(JSON passed GET "${last_out}" mesh_check passed)
if(NOT passed)
  message(FATAL_ERROR "bundled hull does not pass its check: ${last_out}")
endif()
if(NOT EXISTS ${WORK}/run/hull-iso.png)
  message(FATAL_ERROR "breach run did not write its picture")
endif()
# Its [bem] sweep: the HDF5 results and both pictures, no checkpoint left behind.
string(JSON bem_file GET "${last_out}" outputs bem)
if(NOT EXISTS ${bem_file} OR NOT EXISTS ${WORK}/run/bem.png OR NOT EXISTS ${WORK}/run/bem-rao.png OR EXISTS ${WORK}/run/bem.h5.checkpoint)
  message(FATAL_ERROR "breach run: BEM outputs missing (${bem_file})")
endif()

