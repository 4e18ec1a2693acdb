# Evaluation modules (issue 4).
