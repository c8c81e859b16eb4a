# The sim module (the renderer, armcal::PlanarTexture users) is linked when it exists; markers
# itself only needs the header-only PlanarTexture interface.
set(armcal_markers_deps armcal::core armcal::camera ${OpenCV_LIBS} PkgConfig::CAIRO Ceres::ceres)
if(TARGET armcal::sim)
  list(APPEND armcal_markers_deps armcal::sim)
endif()
armcal_module(markers DEPS ${armcal_markers_deps})
