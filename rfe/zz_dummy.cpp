namespace rfekit { int dummy_rfe = 0; }
