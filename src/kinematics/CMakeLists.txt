armcal_module(kinematics DEPS armcal::core Eigen3::Eigen yaml-cpp PkgConfig::CAIRO)
