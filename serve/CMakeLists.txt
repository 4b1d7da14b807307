# `pushbench serve` assembled: the session on its engine thread, the workbench view on the
# render thread, the command socket on the I/O threads.
pushbench_module(serve FOLDER serve SOURCES workbench.cpp serve_app.cpp stop_signals.cpp
  USES server session render_view
  EXTERNAL Threads::Threads
  PRIVATE_EXTERNAL spdlog::spdlog)
