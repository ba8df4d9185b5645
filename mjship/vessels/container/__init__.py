"""The S175 container ship (Son & Nomoto; paper A): parameters, dynamics, machinery, plant."""
