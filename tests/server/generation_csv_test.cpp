// The generation records as CSV (csv/generation_csv.hpp): the JSON record's columns in its
// order, CRLF line ends, numbers as the JSON writes them, test columns only when asked.
#include "csv/generation_csv.hpp"

#include <gtest/gtest.h>

namespace ala {
namespace {

GenerationStats record() {
  GenerationStats s;
  s.run = 1;
  s.generation = 12;
  s.best = 31;
  s.mean = 14.2;
  s.min = 10;
  s.median = 12;
  s.std = 4.1;
  s.solved = 0;
  s.agent_steps = 7100;
  s.elapsed_ms = 12.5;
  return s;
}

TEST(GenerationCsv, HeaderHasTheJsonRecordsColumns) {
  EXPECT_EQ(generation_csv_header(false),
            "run,generation,best,mean,min,median,std,solved,agent_steps,elapsed_ms\r\n");
  EXPECT_EQ(generation_csv_header(true),
            "run,generation,best,mean,min,median,std,solved,agent_steps,elapsed_ms,test_mean,"
            "test_survived\r\n");
}

TEST(GenerationCsv, WholeAgesAreIntegersTheRestAsTheJson) {
  EXPECT_EQ(generation_csv_row(record(), false), "1,12,31,14.2,10,12,4.1,0,7100,12.5\r\n");
  GenerationStats s = record();
  s.best = 30.5;    // a mean age over several lives
  s.median = 35.0;  // whole: written 35, not 35.0
  s.mean = 20.0;    // not an age: as the JSON writes it
  EXPECT_EQ(generation_csv_row(s, false), "1,12,30.5,20.0,10,35,4.1,0,7100,12.5\r\n");
}

TEST(GenerationCsv, TestCellsAreEmptyWithoutTestFigures) {
  GenerationStats s = record();
  EXPECT_EQ(generation_csv_row(s, true), "1,12,31,14.2,10,12,4.1,0,7100,12.5,,\r\n");
  s.test_mean = 11.25;
  s.test_survived = 0.25;
  EXPECT_EQ(generation_csv_row(s, true), "1,12,31,14.2,10,12,4.1,0,7100,12.5,11.25,0.25\r\n");
  EXPECT_EQ(generation_csv_row(s, false), "1,12,31,14.2,10,12,4.1,0,7100,12.5\r\n");
}

}  // namespace
}  // namespace ala
