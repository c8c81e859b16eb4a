armcal_module(report DEPS armcal::core ${OpenCV_LIBS} nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::XLSXWRITER)
