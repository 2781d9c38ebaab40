# conda users: `conda env create -f environment.yml && conda activate shiplab`
# Same dependencies as pyproject.toml (core + dev); the package itself is installed by pip.
name: shiplab
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - numpy>=1.26
  - numba>=0.59
  - shapely>=2.0
  - rtree>=1.0
  - pyyaml>=6.0
  - pandas>=2.0
  - matplotlib>=3.7
  - pyarrow>=14
  - pydantic>=2.5
  - tqdm>=4.60
  - scipy>=1.10
  - pytest>=8
  - hypothesis>=6.0
  - ruff>=0.5
  - mypy>=1.8
  - types-pyyaml
  - pandas-stubs
  - nbmake>=1.5
  - ipykernel>=6.0
  - pip
  - pip:
      - -e .
