# The study model and its statistics, without running any job.
ala_test(study_proportions_test proportions_test.cpp LIBS ala_study)
ala_test(study_config_merge_test config_merge_test.cpp LIBS ala_study)
ala_test(study_test study_test.cpp LIBS ala_study)
ala_test(study_result_test study_result_test.cpp LIBS ala_study)
