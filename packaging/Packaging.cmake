# SPDX-License-Identifier: GPL-3.0-or-later
# Installation of the desktop integration and the Debian package (CPack DEB,
# dependencies computed by dpkg-shlibdeps). `cmake --build --preset release
# --target package` writes build/release/rimu_<version>_<arch>.deb.

set(RIMU_APP_ID org.rimu.Station)
install(FILES ${CMAKE_SOURCE_DIR}/packaging/${RIMU_APP_ID}.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${CMAKE_SOURCE_DIR}/packaging/${RIMU_APP_ID}.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${CMAKE_SOURCE_DIR}/resources/icons/${RIMU_APP_ID}.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
foreach(size 48 64 128 256)
  install(FILES ${CMAKE_SOURCE_DIR}/resources/icons/hicolor/${size}x${size}/apps/${RIMU_APP_ID}.png
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps)
endforeach()
# udev rules belong in /usr/lib/udev/rules.d whatever the prefix (Debian policy 10.x)
install(FILES ${CMAKE_SOURCE_DIR}/packaging/60-rimu.rules DESTINATION lib/udev/rules.d)

# man page and Debian changelog, gzipped as Debian wants them
find_program(RIMU_GZIP gzip)
if(RIMU_GZIP)
  foreach(f rimu.1 rimu-station.1 changelog)
    add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/packaging/${f}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/packaging
      COMMAND ${RIMU_GZIP} -9 -n -c ${CMAKE_SOURCE_DIR}/packaging/${f} > ${CMAKE_BINARY_DIR}/packaging/${f}.gz
      DEPENDS ${CMAKE_SOURCE_DIR}/packaging/${f} VERBATIM)
  endforeach()
  add_custom_target(rimu_packaging_files ALL DEPENDS ${CMAKE_BINARY_DIR}/packaging/rimu.1.gz
                    ${CMAKE_BINARY_DIR}/packaging/rimu-station.1.gz
                    ${CMAKE_BINARY_DIR}/packaging/changelog.gz)
  install(FILES ${CMAKE_BINARY_DIR}/packaging/rimu.1.gz
                ${CMAKE_BINARY_DIR}/packaging/rimu-station.1.gz
          DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  # a native package (no Debian revision): changelog.gz, not changelog.Debian.gz
  install(FILES ${CMAKE_BINARY_DIR}/packaging/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
install(FILES ${CMAKE_SOURCE_DIR}/packaging/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The guides (user guide, troubleshooting, file formats, firmware, ...) with their images,
# schemas and the firmware example; the example's header goes beside it so it builds from there.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
        FILES_MATCHING PATTERN "*.md" PATTERN "*.schema.json" PATTERN "*.png" PATTERN "*.c"
        PATTERN "*.py")
install(FILES ${CMAKE_SOURCE_DIR}/core/protocol/rimu_protocol.h
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# Translations. Qt 6.4's qt_add_translations embeds the .qm files in the executable by default
# (resource prefix /i18n): then there is nothing to install and this block does nothing. When
# they are kept as files instead, hand them over with
#   qt_add_translations(rimu-station TS_FILES ... QM_FILES_OUTPUT_VARIABLE qm)
#   set_property(GLOBAL APPEND PROPERTY RIMU_QM_FILES ${qm})
# and they are installed to /usr/share/rimu/translations (the station then loads them from
# QCoreApplication::applicationDirPath() + "/../share/rimu/translations").
# This file is included after add_subdirectory(app), so the property is complete here.
get_property(RIMU_QM_FILES GLOBAL PROPERTY RIMU_QM_FILES)
if(RIMU_QM_FILES)
  install(FILES ${RIMU_QM_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/rimu/translations)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rimu)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "RIMU developers")
set(CPACK_PACKAGE_CONTACT "RIMU developers <rimu@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "ground station and lab bench for redundant MEMS IMUs")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
  "RIMU Station connects to a redundant MEMS IMU (boards on a cube) over USB\n serial, plots live data, runs Allan characterisations, computes fusion\n weights for the firmware and compares attitude against a reference. It\n includes the rimu command line and a built-in virtual cube.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Qt loads the SQLite driver of the catalog (app/catalog) as a plugin, which
# shlibdeps cannot see; the offscreen and xcb platform plugins come with libqt6gui6.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt6sql6-sqlite")
# The Python module (python/, in /usr/lib/python3/dist-packages) is built for one python3
# version (its ABI tag) and hands NumPy arrays out (Debian Python policy: the versioned range).
if(RIMU_PYTHON)
  math(EXPR rimu_python_next "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "${CPACK_DEBIAN_PACKAGE_DEPENDS}, python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~), python3 (<< ${Python3_VERSION_MAJOR}.${rimu_python_next}), python3-numpy")
endif()
# The PostgreSQL driver for a lab's shared catalog (docs/catalog.md); a single bench needs
# only SQLite, and without the driver a postgresql:// location says so in one line.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "udev, libqt6sql6-psql")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.org/rimu")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
include(CPack)
