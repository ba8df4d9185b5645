"""The simulator core: dynamics interface, MuJoCo coupling, the closed loop, batch runs, logs and output."""
