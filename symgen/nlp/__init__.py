"""Whole-path optimization (CasADi + IPOPT) of the free-floating robot's joint trajectory:
NLP scenarios (config), the multiple-shooting transcription (problem), warm starts, the
independent verification (verify), the driver (optimize), `symgen optimize` (cli) and the
ctypes bridge to the C playback (playback)."""
