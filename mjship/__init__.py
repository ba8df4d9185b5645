"""mjship: marine-vessel simulation on MuJoCo and ship trajectory-tracking control."""
