# the raybundle CLI
