# owned by the light module
