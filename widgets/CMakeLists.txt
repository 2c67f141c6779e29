# SPDX-License-Identifier: GPL-3.0-or-later
# Qt Widgets and Qt Charts views of core's types: plots, the live view, the
# Allan, PSD, weights, attitude and magnetometer views. They know nothing of
# ports, files or threads: data comes in through the view models of data/.
# Include paths are relative to widgets/.
#
# The view models (data/: snapshots, requests, the live-data interface, the
# min/max envelope) are plain C++ without Qt, in a target of their own, so
# the session and the runners that fill them need no widget library.
add_library(rimu_view_data STATIC
  data/AttitudeData.h
  data/CharacterizationData.h
  data/Envelope.cpp
  data/Envelope.h
  data/LiveData.h
  data/MagCalData.h
)
target_include_directories(rimu_view_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rimu_view_data PUBLIC rimu_core)

add_library(rimu_widgets STATIC
  plot/PlotView.h
  plot/PlotView.cpp
  plot/PlotExport.h
  plot/CurvePlot.h
  plot/Colors.cpp
  allan/CharacterizationView.cpp
  weights/WeightsView.cpp
  psd/PsdView.cpp
  attitude/AttitudeIndicator.cpp
  attitude/Compass.cpp
  attitude/AttitudeView.cpp
  plot/ChartsCurvePlot.cpp
  plot/PainterPlot.cpp
  live/LiveView.cpp
  magcal/MagCalView.cpp
)
target_include_directories(rimu_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rimu_widgets PUBLIC rimu_view_data rimu_core Qt6::Widgets Qt6::Charts Qt6::Svg)
set_target_properties(rimu_widgets PROPERTIES AUTOMOC ON)
