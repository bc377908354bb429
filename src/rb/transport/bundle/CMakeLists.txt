# owned by the bundle module
