-- PostgreSQL schema version 4: the best genome's results in a job's held-out test worlds, per
-- generation (NULL for a job without test worlds), as ../0004_test_stats.sql. best and min become
-- mean ages, which need not be whole numbers: double precision, as mean and median already are
-- (a whole age converts exactly, so every stored integer reads back as the same number).
ALTER TABLE stats ADD COLUMN test_mean double precision;
ALTER TABLE stats ADD COLUMN test_survived double precision;
ALTER TABLE stats ALTER COLUMN best TYPE double precision;
ALTER TABLE stats ALTER COLUMN min TYPE double precision;
