# Fails when a source file breaks the dependency direction of the house style.
# Usage: cmake -DROOT=<tree> [-DSUFFIX=.fixture] -P check_dependency_rules.cmake
#   SUFFIX is appended to the source extensions (the checker's own test tree uses it, so that
#   its deliberately broken files are no source file of the project).
#   <Q...>, <vtk...>, QVTK...   only in widgets/ (not widgets/model/) and app/
#   <dds/...>, apscr_link.h     only in robot_link/src/
#   <opencv2/...>               never in core/, behaviors/ or hardware/
#   <modbus/...>                only in hardware/src/ (the field bus behind its wall)
#   apscr/sim/...               never in hardware/ or onboard/ (the robot's side knows no simulator)
if(NOT ROOT)
  message(FATAL_ERROR "pass -DROOT=<source tree>")
endif()

set(violations "")
function(check_dir dir regex what)
  file(GLOB_RECURSE files LIST_DIRECTORIES false
       "${ROOT}/${dir}/*.hpp${SUFFIX}" "${ROOT}/${dir}/*.h${SUFFIX}" "${ROOT}/${dir}/*.cpp${SUFFIX}"
       "${ROOT}/${dir}/*.cc${SUFFIX}")
  foreach(f IN LISTS files)
    file(STRINGS "${f}" hits REGEX "${regex}")
    foreach(h IN LISTS hits)
      file(RELATIVE_PATH rel "${ROOT}" "${f}")
      string(STRIP "${h}" h)
      list(APPEND violations "${rel}: ${what}: ${h}")
    endforeach()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

set(qt_vtk "^[ \t]*#[ \t]*include[ \t]*[<\"](Q[A-Za-z]|vtk|QVTK)")
set(dds "^[ \t]*#[ \t]*include[ \t]*[<\"](dds/|apscr_link\\.h)")
set(opencv "^[ \t]*#[ \t]*include[ \t]*[<\"]opencv2/")

foreach(d core localization behaviors sim robot_link onboard widgets/model presenter)
  check_dir(${d} "${qt_vtk}" "Qt or VTK below widgets/")
endforeach()
foreach(d core localization behaviors sim robot_link/include onboard widgets presenter app)
  check_dir(${d} "${dds}" "DDS outside robot_link/src")
endforeach()
check_dir(robot_link/include "dds_entity_t|dds_return_t" "DDS type in a public robot_link header")
foreach(d core behaviors hardware)
  check_dir(${d} "${opencv}" "OpenCV in core/, behaviors/ or hardware/")
endforeach()
set(modbus "^[ \t]*#[ \t]*include[ \t]*[<\"]modbus")
foreach(d core localization behaviors sim robot_link onboard widgets app hardware/include)
  check_dir(${d} "${modbus}" "libmodbus outside hardware/src")
endforeach()
set(simulator "^[ \t]*#[ \t]*include[ \t]*[<\"]apscr/sim/")
foreach(d core localization behaviors hardware robot_link onboard)
  check_dir(${d} "${simulator}" "the simulator included by the robot's side")
endforeach()

if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "dependency rules broken (see shared/style.md):\n  ${text}")
endif()
message(STATUS "dependency rules hold in ${ROOT}")
