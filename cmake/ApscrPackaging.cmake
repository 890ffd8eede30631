# Debian packages of the install (CPack's DEB generator), one per component:
#   apscr-common   the resources (plant, maps, cameras, cutting tables, DDS and robot
#                  configurations, the example robot's among them) and the behaviors' README
#   apscr-onboard  apscr-onboard, apscr-io-sim and the robot's systemd unit
#   apscr-station  apscr-station with its desktop entry and icon
#   apscr-tools    the command line, apscr
# Built by scripts/package.sh; dependencies on Debian's libraries come from dpkg-shlibdeps.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME apscr)
set(CPACK_PACKAGE_VENDOR "APSCR")
set(CPACK_PACKAGE_CONTACT "APSCR developers <apscr@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_PREFIX /usr)  # the prefix the DESTDIR install below uses
# The install runs with DESTDIR, so rules that compute paths at install time (the unit's
# ExecStart) see the package's own prefix, /usr, and not CPack's staging folder.
set(CPACK_SET_DESTDIR ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
if(APSCR_BUILD_STATION)
  set(CPACK_COMPONENTS_ALL common onboard station tools)
else()
  set(CPACK_COMPONENTS_ALL common onboard tools)  # an onboard-only build has no station
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)

set(CPACK_DEBIAN_COMMON_PACKAGE_NAME apscr-common)
set(CPACK_DEBIAN_COMMON_PACKAGE_ARCHITECTURE all)
set(CPACK_COMPONENT_COMMON_DESCRIPTION
    "APSCR's shared data: plant, landmark maps, camera models, cutting tables, DDS and robot configurations")

set(CPACK_DEBIAN_ONBOARD_PACKAGE_NAME apscr-onboard)
set(CPACK_COMPONENT_ONBOARD_DEPENDS common)
set(CPACK_COMPONENT_ONBOARD_DESCRIPTION
    "APSCR's robot program: the controller on the I/O board or the plant simulator, its systemd unit (never enabled or restarted by itself), and the I/O board simulator")

set(CPACK_DEBIAN_STATION_PACKAGE_NAME apscr-station)
set(CPACK_COMPONENT_STATION_DEPENDS common)
set(CPACK_COMPONENT_STATION_DESCRIPTION
    "APSCR's operator station: live camera, map, torch and safety state, the operator's go, teleoperation and review")

set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME apscr-tools)
# apscr dry-run runs apscr-onboard (and apscr-io-sim) beside it.
set(CPACK_COMPONENT_TOOLS_DEPENDS common onboard)
set(CPACK_COMPONENT_TOOLS_DESCRIPTION
    "APSCR's command line (apscr): localization, calibration, recording, inspection and dry runs")

include(CPack)
