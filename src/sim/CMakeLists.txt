armcal_module(sim DEPS armcal::camera armcal::core ${OpenCV_LIBS} Threads::Threads)
