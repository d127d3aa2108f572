# Installed by catkin_python_setup() in CMakeLists.txt; do not run it by hand.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["dron_path"], package_dir={"": "src"}))
