# Command-line tools are added here by the simulator/CLI work.
