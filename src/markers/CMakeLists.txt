armcal_module(markers DEPS armcal::core armcal::camera armcal::sim ${OpenCV_LIBS} PkgConfig::CAIRO Ceres::ceres)
