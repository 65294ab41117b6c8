#include <pdfe/base/exceptions.h>
#include <pdfe/scene/entries.h>
#include <pdfe/scene/loads.h>

#include <gtest/gtest.h>

using namespace pdfe;

TEST(Entries, OriginsNameFileAndLine)
{
  scene::EntryOrigins origins;
  origins.index_scene_text("subsection Material\n  set Thickness = 2 # mm\nend\n"
                           "set Name = x\n",
                           "a.prm");
  EXPECT_EQ(origins.origin("Material/Thickness"), "a.prm:2");
  EXPECT_EQ(origins.origin("Name"), "a.prm:4");
  EXPECT_EQ(origins.origin("Material/Density"), "default");
  origins.mark_command_line("Material/Density");
  EXPECT_EQ(origins.origin("Material/Density"), "command line (--set Material/Density)");
}

TEST(Entries, RangeErrorNamesValueAndOrigin)
{
  dealii::ParameterHandler prm;
  prm.enter_subsection("Material");
  prm.declare_entry("Thickness", "-1", dealii::Patterns::Anything());
  prm.leave_subsection();
  scene::EntryOrigins origins;
  origins.index_scene_text("subsection Material\nset Thickness = -1\nend\n", "b.prm");
  scene::Entries entries(prm, origins);
  entries.enter_subsection("Material");
  try
    {
      entries.get_double_above("Thickness", 0);
      FAIL() << "no error";
    }
  catch (const InputError &e)
    {
      EXPECT_EQ(std::string(e.what()), "b.prm:2: Material/Thickness = -1: must be > 0");
    }
}
