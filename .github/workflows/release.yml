# Builds the FMUs on every platform users ask for and merges the binaries into one archive per FMU:
# FMI 2.0 binaries/linux64|win64|darwin64, FMI 3.0 binaries/<arch>-<os> (x86_64-linux, x86_64-windows,
# x86_64-darwin, aarch64-darwin). Each build job uploads its target/fmu folder; the merge job runs
# `cargo xtask fmu --merge`, which refuses a clash or a description that differs between the builds. Each build
# job also builds the cablerobot wheel of its platform (`cargo xtask wheel`: one abi3 wheel for every Python from
# 3.9 on) and runs the paper loop from it in a fresh venv outside the checkout.
name: release

on:
  workflow_dispatch:
  push:
    tags: ["v*"]

permissions:
  contents: read

jobs:
  build:
    name: build (${{ matrix.platform }})
    strategy:
      fail-fast: true
      matrix:
        include:
          - { os: ubuntu-latest, platform: x86_64-linux }
          - { os: windows-latest, platform: x86_64-windows }
          - { os: macos-13, platform: x86_64-darwin }
          - { os: macos-14, platform: aarch64-darwin }
    runs-on: ${{ matrix.os }}
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - name: Build and package the FMUs
        run: cargo xtask fmu
      - uses: actions/setup-python@v5
        with:
          python-version: "3.9"
      - name: Build the wheel (cablesim in Python and this platform's FMUs)
        run: cargo xtask wheel
        env:
          PYTHON: python
      - name: Test the wheel in a fresh venv, outside the checkout
        shell: bash
        run: |
          python -m venv "$RUNNER_TEMP/wheel-venv"
          venv_python="$RUNNER_TEMP/wheel-venv/bin/python"
          [ -x "$venv_python" ] || venv_python="$RUNNER_TEMP/wheel-venv/Scripts/python.exe"
          "$venv_python" -m pip install --quiet target/wheels/cablerobot-*.whl
          cd "$RUNNER_TEMP"
          "$venv_python" -c "import cablesim, cablerobot; r, s = cablesim.run(cablerobot.ssp('CableRobot'), outputs=['plant.y']); assert s['complete'] and abs(r['plant.y'][-1] - 0.4) < 2e-3, r['plant.y'][-1]; print('wheel ok', cablesim.__version__)"
      - uses: actions/upload-artifact@v4
        with:
          name: wheel-${{ matrix.platform }}
          path: target/wheels/*.whl
          if-no-files-found: error
      - uses: actions/upload-artifact@v4
        with:
          name: fmu-${{ matrix.platform }}
          path: |
            target/fmu/*.fmu
            target/fmu/fmi3/*.fmu
          if-no-files-found: error

  merge:
    needs: build
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: actions/download-artifact@v4
        with:
          path: platforms
      - name: Merge every platform's binaries into one archive per FMU
        run: cargo xtask fmu --merge platforms/fmu-x86_64-windows platforms/fmu-x86_64-darwin platforms/fmu-aarch64-darwin
      - uses: actions/upload-artifact@v4
        with:
          name: fmu-all-platforms
          path: target/fmu/merged
          if-no-files-found: error
