-- Issue 13: the best genome's results in a job's held-out test worlds, per generation (NULL for a
-- job without test worlds). best and min become mean ages, which need not be whole numbers; an
-- INTEGER column keeps a REAL that is not integral as it is, so they need no change.
ALTER TABLE stats ADD COLUMN test_mean REAL;
ALTER TABLE stats ADD COLUMN test_survived REAL;
