# rocketgym/spaces.py loaded by path: importing the rocketgym package from here would be circular.
import importlib.util
import os

_path = os.path.join(os.path.dirname(__file__), *[os.pardir] * 3, "rocketgym", "spaces.py")
_spec = importlib.util.spec_from_file_location("_fake_gymnasium_spaces", os.path.normpath(_path))
_mod = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_mod)
Space, Discrete, Box, MultiDiscrete, np_random = _mod.Space, _mod.Discrete, _mod.Box, _mod.MultiDiscrete, _mod.np_random
