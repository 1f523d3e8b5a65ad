georeg_test(report SOURCES report_test.cpp DEPS georeg::report georeg::io GDAL::GDAL)

# The report of a real run (first 6 s of the simulated `ci` flight), opened in
# headless Chromium (Debian `chromium`, installed by scripts/setup.sh): no
# console errors, every image decoded.
georeg_test(report_ci FLIGHT
  SOURCES report_ci_test.cpp
  DEPS georeg::report georeg::pipeline georeg::eval georeg::sim)
if(TARGET test_report_ci)
  find_program(GEOREG_CHROMIUM NAMES chromium chromium-browser google-chrome)
  target_compile_definitions(test_report_ci PRIVATE GEOREG_CHROMIUM="${GEOREG_CHROMIUM}")
endif()
