#include "lineloc/app/command.h"

int main(int argc, char** argv) { return lineloc::app::RunCommandLine(argc, argv); }
