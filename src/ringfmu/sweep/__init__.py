"""LOC range over ring-gap arrangements (seed 000 §4.4), staged and distributed on Dask."""
