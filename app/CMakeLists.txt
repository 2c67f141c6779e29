# SPDX-License-Identifier: GPL-3.0-or-later
add_subdirectory(cli)
add_subdirectory(link)
add_subdirectory(session)
add_subdirectory(station)
add_subdirectory(catalog)
add_subdirectory(report)
