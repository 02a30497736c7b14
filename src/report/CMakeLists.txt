# vantage::report: what a run shows a person: PLplot figures (heatmaps, maps, line charts), the
# top-down video canvas and the MP4 writer.
vantage_module(report
  SOURCES plot.cc simulation_video.cc
  PUBLIC vantage::core vantage::placement vantage::io opencv_core
  PRIVATE PkgConfig::PLPLOT opencv_imgproc opencv_imgcodecs opencv_videoio)
