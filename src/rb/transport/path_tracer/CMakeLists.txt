# owned by the path_tracer module
