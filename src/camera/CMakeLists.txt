armcal_module(camera DEPS armcal::core ${OpenCV_LIBS} Threads::Threads)
