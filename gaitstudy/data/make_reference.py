"""Regenerate gaitstudy/data/reference_gait.npz (the 'reference' initial guess) from a solved gait job.

  .venv/bin/gaitstudy run gaitstudy/data/reference_gait.yaml --out results
  .venv/bin/python gaitstudy/data/make_reference.py results/reference_gait/jobs/*/trajectory.npz
"""

import argparse
from pathlib import Path

from gaitstudy.ocp.guess import REFERENCE_FILE, save_reference

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("trajectory", help="trajectory.npz of a full-cycle able-bodied muscle-driven solution")
parser.add_argument("--out", default=str(Path(__file__).with_name(REFERENCE_FILE)), help="file to write")
args = parser.parse_args()
print(save_reference(args.trajectory, args.out))
