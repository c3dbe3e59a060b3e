"""Simulation: the MuJoCo runtime behind one small interface, events, learning by twitching and walking."""
