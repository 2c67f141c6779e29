# SPDX-License-Identifier: GPL-3.0-or-later
# Qt Widgets (and, later, Qt Charts) views of core's types: plots, the live
# view. They know nothing of ports, files or threads: data comes in through
# small interfaces (live/LiveData.h). Include paths are relative to widgets/.
add_library(rimu_widgets STATIC
  plot/Envelope.cpp
  plot/PlotView.h
  plot/PlotView.cpp
  plot/PlotExport.h
  plot/CurvePlot.h
  plot/Colors.cpp
  allan/SlopeFit.cpp
  allan/CharacterizationData.h
  allan/CharacterizationView.cpp
  weights/WeightsView.cpp
  psd/Welch.cpp
  psd/PsdView.cpp
  attitude/AttitudeData.h
  attitude/AttitudeIndicator.cpp
  attitude/Compass.cpp
  attitude/AttitudeView.cpp
  plot/ChartsCurvePlot.cpp
  plot/PainterPlot.cpp
  live/LiveData.h
  live/LiveView.cpp
  magcal/MagCalData.h
  magcal/MagCalView.cpp
)
target_include_directories(rimu_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rimu_widgets PUBLIC rimu_core Qt6::Widgets Qt6::Charts Qt6::Svg)
set_target_properties(rimu_widgets PROPERTIES AUTOMOC ON)
