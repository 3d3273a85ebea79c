namespace rfekit { int dummy_optim = 0; }
