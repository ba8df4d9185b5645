"""The CyberShip II model ship (paper B): parameters, dynamics, the batched fleet."""
