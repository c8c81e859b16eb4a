# The whole job: config → camera → map validation → poses → FK → identification → IK → estimation → report.
armcal_module(pipeline DEPS armcal::core armcal::camera armcal::sim armcal::markers armcal::kinematics
              armcal::calibration armcal::estimation armcal::report ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json)
