# vantage::report: what a run shows a person: the recorder of closed-loop runs (timeline, events,
# summary, figures, video), PLplot figures (heatmaps, maps, line charts), the top-down video
# canvas, the MP4 writer and the progress bar.
vantage_module(report
  SOURCES plot.cc progress.cc run_report.cc simulation_video.cc traffic.cc
  PUBLIC vantage::core vantage::placement vantage::schedule vantage::io vantage::loop opencv_core
  PRIVATE PkgConfig::PLPLOT nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs
          opencv_videoio)
