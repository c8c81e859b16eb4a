armcal_module(report DEPS armcal::core armcal::camera ${OpenCV_LIBS} nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::XLSXWRITER)
