armcal_module(calibration DEPS armcal::core armcal::camera armcal::kinematics armcal::markers armcal::sim
              Ceres::ceres ${OpenCV_LIBS} yaml-cpp Threads::Threads)
