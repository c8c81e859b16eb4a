armcal_module(report DEPS armcal::core nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::XLSXWRITER)
