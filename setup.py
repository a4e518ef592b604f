# Installs the Python package src/osmag_llm; used by catkin_python_setup() in CMakeLists.txt.
# Do not run it directly (catkin calls it for the devel and install spaces).
from setuptools import find_packages, setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=find_packages('src'),
    package_dir={'': 'src'},
))
