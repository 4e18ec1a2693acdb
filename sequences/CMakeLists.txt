# vti_sequences: the synthetic sequence generator (issue 3).
