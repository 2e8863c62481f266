# deploy tests
