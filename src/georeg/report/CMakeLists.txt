# `georeg report` (issue 8): a self-contained HTML report of a run with its
# figures as PNG (GDAL's PNG driver), on top of eval and pipeline.
georeg_module(report
  SOURCES image.cpp png.cpp figures.cpp report.cpp
  PUBLIC_DEPS georeg::common georeg::sensors georeg::io georeg::model georeg::eval
  PRIVATE_DEPS georeg::pipeline GDAL::GDAL nlohmann_json::nlohmann_json)
