# vantage::apriltag: libapriltag's tag families by name (header-only).
vantage_module(apriltag HEADER_ONLY
  PUBLIC PkgConfig::APRILTAG apriltag::utils)
