armcal_module(core DEPS Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(armcal_core PUBLIC ${OpenCV_INCLUDE_DIRS})
